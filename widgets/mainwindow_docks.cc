// Docks of the inspection tools (view comparison, homography inspector, live preview, window
// labelling, evaluation panel), added to the studio's window in one place. MainWindow's
// constructor calls AddInspectionDocks() after its own docks exist; it makes the docks'
// widgets and their pages, the Compare views job, and connects the inspector, the live preview
// and the labelling, in steps that share an InspectionDocks.
//
// The docks share one InspectionSession: the map of the project (loaded in a job), its two
// synthesizers, the synthetic world's renderer for actual views when the project has a world,
// and the object recogniser when the project names a model (settings "object_model"). A
// session job generates the views of a route's locations for the comparison; the inspector
// follows the comparison's selection; dragging a route vertex previews the selected location.
#include <QAction>
#include <QDockWidget>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QMenuBar>
#include <QPushButton>
#include <QStandardPaths>
#include <QStatusBar>
#include <QVBoxLayout>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>

#include "engine/core/log.h"
#include "engine/mapping/map_io.h"
#include "engine/pipeline/pipeline_settings.h"
#include "engine/pipeline/project_export.h"
#include "engine/pipeline/train_recogniser.h"
#include "engine/recognition/object_recognizer.h"
#include "engine/recognition/training_set.h"
#include "engine/route/placement.h"
#include "engine/route/route.h"
#include "engine/world/condition.h"
#include "engine/world/renderer.h"
#include "engine/world/scene.h"
#include "widgets/evaluation_panel.h"
#include "widgets/homography_inspector.h"
#include "widgets/job_runner.h"
#include "widgets/live_preview.h"
#include "widgets/main_window.h"
#include "widgets/map_view.h"
#include "widgets/route_document.h"
#include "widgets/studio_project.h"
#include "widgets/view_comparison.h"
#include "widgets/window_label_editor.h"

namespace viewseq::widgets {
namespace {

namespace fs = std::filesystem;

constexpr int kRecognitionWindowPx = 20;

// What the inspection docks share. Built on a worker thread, then only read.
struct InspectionSession {
  std::filesystem::path map_dir;
  Map map;
  std::vector<Eigen::Vector3d> points;
  std::shared_ptr<const ViewSynthesizer> proposed;
  std::shared_ptr<const ScalingSynthesizer> scaling;
  std::shared_ptr<const Renderer> renderer;            // null without a synthetic world
  std::shared_ptr<const ObjectRecognizer> recognizer;  // null without a model
};

// The current session, read by the preview worker and replaced on the GUI thread.
class SessionSlot {
 public:
  std::shared_ptr<const InspectionSession> Get() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return session_;
  }
  void Set(std::shared_ptr<const InspectionSession> session) {
    std::lock_guard<std::mutex> lock(mutex_);
    session_ = std::move(session);
  }

 private:
  mutable std::mutex mutex_;
  std::shared_ptr<const InspectionSession> session_;
};

// The compared location's generated views, kept for the inspector.
struct ComparedRoute {
  int route_id = -1;
  std::vector<Location> locations;
  std::vector<GeneratedView> proposed;
};

Route EngineRoute(const StudioRoute& route) {
  Route r;
  r.name = route.name.toStdString();
  r.vertices = route.vertices;
  return r;
}

// Window classes of an image: the recogniser's when there is one, else the majority of a
// label image (synthetic ground truth or labels warped from the keyframes).
std::vector<ObjectClass> WindowClasses(const InspectionSession& s, const cv::Mat& image,
                                       const cv::Mat& labels) {
  std::vector<ObjectClass> classes;
  if (image.empty()) return classes;
  if (s.recognizer && s.recognizer->grid().Fits(image.size())) {
    for (const WindowRecognition& w : s.recognizer->RecognizeWindows(image)) {
      classes.push_back(w.label);
    }
    return classes;
  }
  if (!labels.empty()) {
    return MajorityWindowLabels(labels, WindowGrid(labels.cols, labels.rows, kRecognitionWindowPx));
  }
  return classes;
}

std::vector<cv::Rect> WindowRects(const InspectionSession& s, const cv::Size& size) {
  const WindowGrid grid = s.recognizer && s.recognizer->grid().Fits(size)
                              ? s.recognizer->grid()
                              : WindowGrid(size.width, size.height, kRecognitionWindowPx);
  std::vector<cv::Rect> rects;
  for (int i = 0; i < grid.count(); ++i) rects.push_back(grid.WindowRect(i));
  return rects;
}

std::shared_ptr<InspectionSession> LoadSession(const StudioProject& project,
                                               const Progress& progress) {
  auto s = std::make_shared<InspectionSession>();
  progress.Update(0.0, "loading the map");
  s->map_dir = project.io.map_dir;
  s->map = LoadMap(project.io.map_dir);
  for (const MapPoint& p : s->map.points) s->points.push_back(p.point_in_world);
  progress.Update(0.3, "indexing map points");
  s->proposed = std::make_shared<ViewSynthesizer>(s->map);
  s->scaling = std::make_shared<ScalingSynthesizer>(s->map, s->proposed->shared_images());
  progress.Update(0.5, "loading keyframe images");
  s->proposed->images().LoadAll();
  if (!project.io.world.empty()) {
    progress.Update(0.8, "building the world");
    s->renderer = std::make_shared<Renderer>(ResolveWorld(project.io.world));
  }
  fs::path model;
  if (project.io.settings.contains("object_model") &&
      project.io.settings["object_model"].is_string()) {
    model = project.io.settings["object_model"].get<std::string>();
  } else {
    // The model an evaluation (or `viewseq demo`) left beside a route's views.
    for (const auto& [name, views] : project.io.views_dirs) {
      if (fs::exists(views.parent_path() / "models" / "objects.svm")) {
        model = views.parent_path() / "models" / "objects.svm";
        break;
      }
    }
  }
  if (!model.empty()) {
    s->recognizer = std::make_shared<ObjectRecognizer>(ObjectRecognizer::Load(model));
  }
  progress.Update(1.0, "map loaded");
  return s;
}

// The views of `chosen`'s locations from session `s`: proposed, scaled and (with a world)
// actual, with their windows and classes for the comparison (`locations`); the proposed
// views are kept in the result for the inspector. Runs in the Compare views job.
std::shared_ptr<ComparedRoute> CompareRoute(const InspectionSession& s, const StudioRoute& chosen,
                                            const Progress& progress,
                                            std::vector<ComparisonLocation>* locations) {
  PlacementOptions placement;
  placement.spacing_m = chosen.spacing_m;
  const Route engine_route = EngineRoute(chosen);
  auto result = std::make_shared<ComparedRoute>();
  result->route_id = chosen.id;
  result->locations = PlaceLocations(engine_route, placement);
  const Camera camera = s.proposed->options().camera;
  const Condition condition = ConditionPreset("acquisition");
  for (std::size_t i = 0; i < result->locations.size(); ++i) {
    const Location& l = result->locations[i];
    progress.Sub(0.3, 1.0).Update(static_cast<double>(i) / result->locations.size(),
                                  "generating views");
    GeneratedView proposed = s.proposed->Generate(l.world_from_cam);
    const GeneratedView scaled = s.scaling->Generate(l.world_from_cam);
    ComparisonLocation c;
    c.name = l.id;
    if (s.renderer) {
      const RenderResult actual = s.renderer->Render(camera, l.world_from_cam, condition);
      c.actual.image_bgr = actual.color;
      c.actual.window_rects = WindowRects(s, actual.color.size());
      c.actual.window_classes = WindowClasses(s, actual.color, actual.labels);
    }
    c.proposed.image_bgr = proposed.image;
    c.proposed.window_rects = WindowRects(s, proposed.image.size());
    c.proposed.window_classes = WindowClasses(s, proposed.image, proposed.labels);
    c.scaled.image_bgr = scaled.image;
    c.scaled.window_rects = WindowRects(s, scaled.image.size());
    c.scaled.window_classes = WindowClasses(s, scaled.image, scaled.labels);
    ComputeComparisonFigures(&c);
    locations->push_back(std::move(c));
    result->proposed.push_back(std::move(proposed));
  }
  return result;
}

}  // namespace

// What the inspection docks' steps share: the session, the compared route, the docks' widgets
// and the buttons of their pages.
struct MainWindow::InspectionDocks {
  std::shared_ptr<SessionSlot> session;
  std::shared_ptr<ComparedRoute> compared;
  ViewComparison* comparison = nullptr;
  HomographyInspector* inspector = nullptr;
  WindowLabelEditor* labelling = nullptr;
  EvaluationPanel* evaluation = nullptr;
  LivePreview* preview = nullptr;
  QPushButton* compare_button = nullptr;
  QLabel* compare_note = nullptr;
  QPushButton* open_image = nullptr;
  QPushButton* save_labels = nullptr;
};

void MainWindow::AddInspectionDocks(QMenu* jobs_menu, QAction* before) {
  InspectionDocks docks;
  docks.session = std::make_shared<SessionSlot>();
  docks.compared = std::make_shared<ComparedRoute>();

  docks.comparison = new ViewComparison(this);
  docks.inspector = new HomographyInspector(this);
  docks.labelling = new WindowLabelEditor(this);
  docks.evaluation = new EvaluationPanel(this);
  docks.preview = new LivePreview(
      [session = docks.session](const PreviewRequest& request) {
        const std::shared_ptr<const InspectionSession> s = session->Get();
        if (!s) throw Error("the map is not loaded: compare a route first");
        return MakeSynthesisPreviewGenerator(s->proposed, s->scaling)(request);
      },
      this);

  AddInspectionPages(docks);
  AddCompareViews(docks, jobs_menu, before);
  ConnectInspector(docks);
  ConnectLivePreview(docks);
  ConnectLabelling(docks);

  // Evaluation: the workflow (mainwindow_workflow.cc) gives the panel its runner for the
  // selected route; the panel's own button runs it again.
}

void MainWindow::AddInspectionPages(InspectionDocks& docks) {
  auto* comparison = docks.comparison;
  auto* inspector = docks.inspector;
  auto* labelling = docks.labelling;
  auto* evaluation = docks.evaluation;
  auto* preview = docks.preview;
  // Comparison dock: a button generates the views of the last route's locations.
  auto* comparison_page = new QWidget(this);
  auto* comparison_layout = new QVBoxLayout(comparison_page);
  comparison_layout->setContentsMargins(4, 2, 4, 2);
  auto* compare_bar = new QHBoxLayout();
  auto* compare_button = docks.compare_button =
      new QPushButton(tr("Compare the selected route's views"), this);
  auto* compare_note = docks.compare_note = new QLabel(this);
  compare_bar->addWidget(compare_button);
  compare_bar->addWidget(compare_note, 1);
  comparison_layout->addLayout(compare_bar);
  comparison_layout->addWidget(comparison, 1);

  auto* labelling_page = new QWidget(this);
  auto* labelling_layout = new QVBoxLayout(labelling_page);
  auto* label_bar = new QHBoxLayout();
  auto* open_image = docks.open_image = new QPushButton(tr("Open image..."), this);
  auto* save_labels = docks.save_labels = new QPushButton(tr("Save window labels..."), this);
  label_bar->addWidget(open_image);
  label_bar->addWidget(save_labels);
  label_bar->addStretch(1);
  labelling_layout->addLayout(label_bar);
  labelling_layout->addWidget(labelling, 1);

  struct DockSpec {
    QWidget* widget;
    QString title;
    const char* name;
  };
  const DockSpec specs[] = {{comparison_page, tr("View comparison"), "ViewComparisonDock"},
                            {inspector, tr("Homography inspector"), "HomographyInspectorDock"},
                            {preview, tr("Live preview"), "LivePreviewDock"},
                            {labelling_page, tr("Window labelling"), "WindowLabellingDock"},
                            {evaluation, tr("Evaluation"), "EvaluationDock"}};
  QMenu* menu = menuBar()->addMenu(tr("&Inspect"));
  QDockWidget* first = nullptr;
  for (const DockSpec& spec : specs) {
    auto* dock = new QDockWidget(spec.title, this);
    dock->setObjectName(QString::fromLatin1(spec.name));
    dock->setWidget(spec.widget);
    addDockWidget(Qt::BottomDockWidgetArea, dock);
    if (first) {
      tabifyDockWidget(first, dock);
    } else {
      first = dock;
    }
    dock->hide();
    menu->addAction(dock->toggleViewAction());
    // The first time one is shown the bottom area gets half the window's height: the
    // comparison is the view a user judges by, and its dock's size hint is much smaller.
    connect(dock, &QDockWidget::visibilityChanged, this, [this, dock](bool visible) {
      if (!visible || dock->isFloating() || dock->property("viewseqSized").toBool()) return;
      for (QDockWidget* other : findChildren<QDockWidget*>()) {
        if (dockWidgetArea(other) == Qt::BottomDockWidgetArea) {
          other->setProperty("viewseqSized", true);
        }
      }
      resizeDocks({dock}, {std::max(dock->sizeHint().height(), height() / 2)}, Qt::Vertical);
    });
  }
}

void MainWindow::AddCompareViews(InspectionDocks& docks, QMenu* jobs_menu, QAction* before) {
  auto session = docks.session;
  auto compared = docks.compared;
  auto* comparison = docks.comparison;
  auto* compare_button = docks.compare_button;
  auto* compare_note = docks.compare_note;
  // Jobs menu: generating a route's views and evaluating localization run in their docks.
  auto show_dock = [this](const char* name) {
    if (auto* dock = findChild<QDockWidget*>(QString::fromLatin1(name))) {
      dock->show();
      dock->raise();
    }
  };
  auto* compare = new QAction(tr("&Compare views"), this);
  compare->setObjectName(QStringLiteral("CompareViewsAction"));
  compare->setToolTip(
      tr("Generate the proposed and scaled views of the selected route's "
         "locations and compare them with the actual ones"));
  jobs_menu->insertAction(before, compare);
  connect(compare, &QAction::triggered, this, [=] {
    show_dock("ViewComparisonDock");
    compare_button->click();
  });

  connect(compare_button, &QPushButton::clicked, this, [=, this] {
    const StudioProject project = this->project();
    // The route of the workflow (the selected one), else the last drawn one.
    const StudioRoute* route = routes()->Find(WorkflowRoute());
    if (route == nullptr || route->vertices.size() < 2) {
      route = nullptr;
      for (const StudioRoute& r : routes()->routes()) {
        if (r.editable && r.vertices.size() >= 2) route = &r;
      }
    }
    if (project.io.map_dir.empty() || !route) {
      compare_note->setText(tr("Needs a map and a drawn route."));
      return;
    }
    const StudioRoute chosen = *route;
    std::shared_ptr<const InspectionSession> existing = session->Get();
    jobs()->Start(tr("Compare views"), [=](const Progress& progress) -> std::function<void()> {
      std::shared_ptr<const InspectionSession> s = existing;
      if (!s || s->map_dir != project.io.map_dir) s = LoadSession(project, progress.Sub(0, 0.3));
      std::vector<ComparisonLocation> locations;
      const std::shared_ptr<ComparedRoute> result = CompareRoute(*s, chosen, progress, &locations);
      return [=] {
        session->Set(s);
        *compared = std::move(*result);
        compare_note->setText(
            s->recognizer
                ? MainWindow::tr("markers: object recogniser")
                : MainWindow::tr("markers: label images (no object model in the project)"));
        comparison->SetLocations(locations);
      };
    });
  });
}

void MainWindow::ConnectInspector(InspectionDocks& docks) {
  auto session = docks.session;
  auto compared = docks.compared;
  auto* comparison = docks.comparison;
  auto* inspector = docks.inspector;
  connect(comparison, &ViewComparison::CurrentLocationChanged, this, [=, this](int index) {
    const std::shared_ptr<const InspectionSession> s = session->Get();
    if (!s || index < 0 || index >= static_cast<int>(compared->proposed.size())) return;
    map_view()->SetSelectedLocation(compared->route_id, index);
    inspector->SetView(
        MakeInspectedView(compared->proposed[index], s->map.keyframes, &s->points,
                          s->proposed->options().near_m, s->proposed->options().far_m),
        [s](int k) { return s->proposed->images().Image(k); });
  });
  connect(inspector, &HomographyInspector::FrustumChanged, this,
          [=, this](const WindowFrustumGeometry& g) {
            const std::shared_ptr<const InspectionSession> s = session->Get();
            map_view()->SetOverlay(s ? FrustumOverlay(g, s->points) : MapOverlay());
            if (!g.valid) return;
            statusBar()->showMessage(tr("window %1: %2 points in its frustum, source keyframe %3")
                                         .arg(g.window)
                                         .arg(g.point_ids.size())
                                         .arg(g.source_keyframe),
                                     5000);
          });
}

void MainWindow::ConnectLivePreview(InspectionDocks& docks) {
  auto session = docks.session;
  auto compared = docks.compared;
  auto* comparison = docks.comparison;
  auto* preview = docks.preview;
  // Live preview: dragging a vertex of the compared route moves its locations; the selected
  // one is regenerated while dragging.
  connect(map_view(), &MapView::VertexDragged, this,
          [=, this](int route_id, int, const Eigen::Vector2d&) {
            if (!session->Get() || route_id != compared->route_id) return;
            const StudioRoute* route = routes()->Find(route_id);
            if (!route) return;
            PlacementOptions placement;
            placement.spacing_m = route->spacing_m;
            std::vector<Location> moved;
            try {
              moved = PlaceLocations(EngineRoute(*route), placement);
            } catch (const Error&) {
              return;
            }
            const int index =
                std::clamp(comparison->CurrentIndex(), 0, static_cast<int>(moved.size()) - 1);
            if (moved.empty()) return;
            PreviewRequest request;
            request.location_index = index;
            request.position_in_world = moved[index].world_from_cam.translation;
            request.heading_rad = moved[index].heading_rad;
            preview->Request(request);
          });
  // Dragging a location (select tool) previews the views at the cursor, facing as the
  // location does; the route itself does not change.
  connect(map_view(), &MapView::LocationDragged, this,
          [=, this](int route_id, int index, const Eigen::Vector2d& point) {
            if (!session->Get()) {
              statusBar()->showMessage(
                  tr("Live preview: compare a route first (Jobs > Compare views) so that the map "
                     "is loaded"),
                  3000);
              return;
            }
            const StudioRoute* route = routes()->Find(route_id);
            if (!route) return;
            const std::vector<SceneLocation> placed =
                PlaceRouteLocations(route->vertices, route->spacing_m);
            if (index < 0 || index >= static_cast<int>(placed.size())) return;
            if (auto* dock = findChild<QDockWidget*>(QStringLiteral("LivePreviewDock"))) {
              if (!dock->isVisible()) {
                dock->show();
                dock->raise();
              }
            }
            PreviewRequest request;
            request.location_index = index;
            request.position_in_world =
                Eigen::Vector3d(point.x(), point.y(), placed[index].position.z());
            request.heading_rad = placed[index].heading_rad;
            preview->Request(request);
          });
  connect(preview, &LivePreview::StatusMessage, this,
          [this](const QString& text) { statusBar()->showMessage(text, 3000); });
}

void MainWindow::ConnectLabelling(InspectionDocks& docks) {
  auto* labelling = docks.labelling;
  auto* open_image = docks.open_image;
  auto* save_labels = docks.save_labels;
  connect(open_image, &QPushButton::clicked, this, [=, this] {
    const QString file = QFileDialog::getOpenFileName(this, tr("Open image to label"), {},
                                                      tr("Images (*.png *.jpg *.jpeg *.tif)"));
    if (file.isEmpty()) return;
    try {
      labelling->OpenImage(file.toStdString());
    } catch (const std::exception& e) {
      statusBar()->showMessage(QString::fromUtf8(e.what()), 8000);
    }
  });
  connect(save_labels, &QPushButton::clicked, this, [=, this] {
    const QString file = QFileDialog::getSaveFileName(this, tr("Save window labels"),
                                                      QStringLiteral("window_labels.json"),
                                                      tr("Window labels (*.json)"));
    if (file.isEmpty()) return;
    try {
      labelling->Save(file.toStdString());
    } catch (const std::exception& e) {
      statusBar()->showMessage(QString::fromUtf8(e.what()), 8000);
    }
  });
  connect(labelling, &WindowLabelEditor::TrainingFinished, this,
          [this](bool, const QString& report) { statusBar()->showMessage(report, 10000); });
  // The recogniser trains with the project's settings; a malformed tree keeps the last ones.
  auto training_settings = [this, labelling] {
    try {
      labelling->SetTrainingOptions(RecogniserTrainingOptionsFor(
          PipelineSettingsFromProject(project().io.settings, project().io.file.string()), {}));
    } catch (const std::exception& e) {
      LogWarning(std::string("window labelling keeps its training settings: ") + e.what());
    }
  };
  connect(this, &MainWindow::ProjectChanged, labelling, training_settings);
  training_settings();
}

}  // namespace viewseq::widgets
