#include "widgets/homography_inspector.h"

#include <QComboBox>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QSplitter>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

#include "engine/core/rng.h"
#include "engine/synthesis/bucket_index.h"
#include "widgets/view_comparison_canvas.h"

namespace viewseq::widgets {
namespace {

// Pixel corners of a window's outer edges: TL, TR, BR, BL.
std::array<Eigen::Vector2d, 4> RectCorners(const cv::Rect& r) {
  const double x0 = r.x - 0.5, y0 = r.y - 0.5;
  const double x1 = r.x + r.width - 0.5, y1 = r.y + r.height - 0.5;
  return {Eigen::Vector2d(x0, y0), Eigen::Vector2d(x1, y0), Eigen::Vector2d(x1, y1),
          Eigen::Vector2d(x0, y1)};
}

QColor RuleColour(FillRule rule) {
  switch (rule) {
    case FillRule::kHomography:
      return QColor(40, 200, 90);
    case FillRule::kSkyRotation:
      return QColor(80, 160, 255);
    case FillRule::kSkyRotationBeyond5Deg:
      return QColor(255, 150, 30);
    case FillRule::kUnfilled:
      return QColor(230, 30, 30);
    case FillRule::kScaling:
      return QColor(170, 90, 220);
    case FillRule::kNeighbourDepth:
      return QColor(190, 220, 60);
    case FillRule::kPlaneOnGround:
      return QColor(20, 150, 140);
    case FillRule::kSkyLifted:
      return QColor(150, 210, 255);
    case FillRule::kGroundNearby:
      return QColor(120, 120, 200);
    case FillRule::kSweptPlane:
      return QColor(240, 110, 170);
  }
  return QColor(230, 30, 30);
}

// A distinct colour per keyframe id (golden-ratio hue steps).
QColor KeyframeColour(int keyframe) {
  if (keyframe < 0) return QColor(230, 30, 30);
  const double hue = std::fmod(0.13 + keyframe * 0.61803398875, 1.0);
  return QColor::fromHsvF(static_cast<float>(hue), 0.75f, 0.95f);
}

// Dark blue (no points) to yellow (the most points of the view), on a log scale.
QColor PointCountColour(int count, int max_count) {
  if (count <= 0) return QColor(20, 20, 90);
  const double t = max_count > 1 ? std::log1p(count) / std::log1p(max_count) : 1.0;
  return QColor::fromRgbF(static_cast<float>(0.15 + 0.85 * t), static_cast<float>(0.2 + 0.7 * t),
                          static_cast<float>(0.6 * (1.0 - t)));
}

QString Number(double v, int digits) { return QString::number(v, 'g', digits); }

}  // namespace

MapOverlay FrustumOverlay(const WindowFrustumGeometry& geometry,
                          const std::vector<Eigen::Vector3d>& points) {
  MapOverlay overlay;
  if (!geometry.valid) return overlay;
  const auto& far = geometry.far_corners_in_world;
  for (int i = 0; i < 4; ++i) {
    overlay.segments.push_back({geometry.apex_in_world, far[i]});
    overlay.segments.push_back({far[i], far[(i + 1) % 4]});
  }
  for (int id : geometry.point_ids) {
    if (id >= 0 && id < static_cast<int>(points.size())) overlay.points.push_back(points[id]);
  }
  if (geometry.has_plane) overlay.patches.push_back(geometry.plane_corners_in_world);
  return overlay;
}

std::optional<std::array<Eigen::Vector2d, 4>> ProjectedQuadrilateral(const WindowRecord& record,
                                                                     const Camera& source_camera) {
  if (record.source_keyframe < 0 || record.rule == FillRule::kUnfilled) return std::nullopt;
  std::array<Eigen::Vector2d, 4> out;
  const auto corners = RectCorners(record.rect);
  for (int i = 0; i < 4; ++i) {
    const auto p = SourcePixelOf(record, source_camera, corners[i]);
    if (!p) return std::nullopt;
    out[i] = *p;
  }
  return out;
}

InspectedView MakeInspectedView(const GeneratedView& view, const std::vector<Keyframe>& keyframes,
                                const std::vector<Eigen::Vector3d>* points, double near_m,
                                double far_m, int samples_per_edge) {
  InspectedView out;
  out.image_bgr = view.image;
  out.camera = view.camera;
  out.world_from_cam = view.world_from_cam;
  std::optional<BucketIndex> index;
  if (points && !points->empty()) index.emplace(*points, 2.0);
  samples_per_edge = std::max(1, samples_per_edge);
  for (const WindowRecord& record : view.windows) {
    InspectedWindow window;
    window.record = record;
    const int k = record.source_keyframe;
    if (k >= 0 && k < static_cast<int>(keyframes.size()) && record.rule != FillRule::kUnfilled) {
      const auto corners = RectCorners(record.rect);
      for (int e = 0; e < 4; ++e) {
        const Eigen::Vector2d& a = corners[e];
        const Eigen::Vector2d& b = corners[(e + 1) % 4];
        for (int s = 0; s < samples_per_edge; ++s) {
          const double t = static_cast<double>(s) / samples_per_edge;
          if (auto p = SourcePixelOf(record, keyframes[k].camera, a + t * (b - a))) {
            window.source_outline.push_back(*p);
          }
        }
      }
    }
    if (index) {
      const Frustum frustum =
          Frustum::ForWindow(view.camera, view.world_from_cam, record.rect, near_m, far_m);
      window.point_ids = index->Query(frustum);
    }
    out.windows.push_back(std::move(window));
  }
  return out;
}

WindowFrustumGeometry ComputeWindowFrustum(const InspectedView& view, int window, double far_m) {
  WindowFrustumGeometry g;
  if (window < 0 || window >= static_cast<int>(view.windows.size())) return g;
  const InspectedWindow& w = view.windows[window];
  const WindowRecord& r = w.record;
  g.valid = true;
  g.window = window;
  g.apex_in_world = view.world_from_cam.translation;
  g.has_plane = (r.rule == FillRule::kHomography || r.rule == FillRule::kNeighbourDepth ||
                 r.rule == FillRule::kPlaneOnGround) &&
                r.plane_depth_m > 0;
  g.point_ids = w.point_ids;
  g.source_keyframe = r.source_keyframe;
  const double far_depth = g.has_plane ? std::max(far_m, 1.25 * r.plane_depth_m) : far_m;
  const auto corners = RectCorners(r.rect);
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector3d ray = view.camera.Unproject(corners[i]);
    ray /= ray.z();  // depth 1 along the optical axis
    g.far_corners_in_world[i] = view.world_from_cam * (far_depth * ray);
    if (g.has_plane) g.plane_corners_in_world[i] = view.world_from_cam * (r.plane_depth_m * ray);
  }
  return g;
}

HomographyInspector::HomographyInspector(QWidget* parent) : QWidget(parent) {
  auto* layout = new QHBoxLayout(this);
  auto* left = new QVBoxLayout();
  auto* bar = new QHBoxLayout();
  colouring_box_ = new QComboBox(this);
  colouring_box_->addItem(tr("No colouring"), static_cast<int>(Colouring::kNone));
  colouring_box_->addItem(tr("Colour by rule"), static_cast<int>(Colouring::kByRule));
  colouring_box_->addItem(tr("Colour by number of points"),
                          static_cast<int>(Colouring::kByPointCount));
  colouring_box_->addItem(tr("Colour by source keyframe"),
                          static_cast<int>(Colouring::kBySourceKeyframe));
  bar->addWidget(new QLabel(tr("Windows:"), this));
  bar->addWidget(colouring_box_);
  bar->addStretch(1);
  left->addLayout(bar);
  canvas_ = new ViewCanvas(this);
  canvas_->SetMarkersVisible(false);
  canvas_->SetPlaceholder(tr("no generated view"));
  left->addWidget(canvas_, 1);
  legend_ = new QLabel(this);
  legend_->setTextFormat(Qt::RichText);
  left->addWidget(legend_);
  layout->addLayout(left, 3);

  auto* right = new QVBoxLayout();
  auto* details_box = new QGroupBox(tr("Window"), this);
  auto* details_layout = new QVBoxLayout(details_box);
  details_ = new QLabel(tr("Click a window of the view."), details_box);
  details_->setTextInteractionFlags(Qt::TextSelectableByMouse);
  details_->setWordWrap(true);
  details_layout->addWidget(details_);
  right->addWidget(details_box);

  auto* matrix_box = new QGroupBox(tr("Homography (window pixel to source view pixel)"), this);
  auto* matrix_layout = new QVBoxLayout(matrix_box);
  matrix_ = new QTableWidget(3, 3, matrix_box);
  matrix_->horizontalHeader()->setVisible(false);
  matrix_->verticalHeader()->setVisible(false);
  matrix_->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  matrix_->verticalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  matrix_->setEditTriggers(QAbstractItemView::NoEditTriggers);
  matrix_->setFixedHeight(3 * 26 + 4);
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) matrix_->setItem(r, c, new QTableWidgetItem(QStringLiteral("-")));
  }
  matrix_layout->addWidget(matrix_);
  right->addWidget(matrix_box);

  auto* source_box = new QGroupBox(tr("Source keyframe"), this);
  auto* source_layout = new QVBoxLayout(source_box);
  source_canvas_ = new ViewCanvas(source_box);
  source_canvas_->SetPlaceholder(tr("no source"));
  source_canvas_->setMinimumSize(240, 150);
  source_layout->addWidget(source_canvas_);
  right->addWidget(source_box, 1);
  layout->addLayout(right, 2);

  connect(canvas_, &ViewCanvas::WindowClicked, this, &HomographyInspector::SelectWindow);
  connect(colouring_box_, &QComboBox::currentIndexChanged, this, [this](int i) {
    SetColouring(static_cast<Colouring>(colouring_box_->itemData(i).toInt()));
  });
  UpdateDetails();
}

void HomographyInspector::SetView(InspectedView view, KeyframeImageProvider keyframe_images) {
  view_ = std::move(view);
  keyframe_images_ = std::move(keyframe_images);
  canvas_->SetImage(view_.image_bgr);
  std::vector<cv::Rect> rects;
  rects.reserve(view_.windows.size());
  for (const InspectedWindow& w : view_.windows) rects.push_back(w.record.rect);
  canvas_->SetWindows(std::move(rects));
  canvas_->SetGridVisible(true);
  selected_ = -1;
  UpdateTints();
  SelectWindow(-1);
}

void HomographyInspector::SetColouring(Colouring colouring) {
  colouring_ = colouring;
  const int item = colouring_box_->findData(static_cast<int>(colouring));
  if (item >= 0 && colouring_box_->currentIndex() != item) colouring_box_->setCurrentIndex(item);
  UpdateTints();
}

std::vector<QColor> HomographyInspector::WindowTints() const {
  std::vector<QColor> tints;
  if (colouring_ == Colouring::kNone) return tints;
  int max_points = 0;
  for (const InspectedWindow& w : view_.windows) {
    max_points = std::max(max_points, w.record.point_count);
  }
  for (const InspectedWindow& w : view_.windows) {
    QColor c;
    switch (colouring_) {
      case Colouring::kByRule:
        c = RuleColour(w.record.rule);
        break;
      case Colouring::kByPointCount:
        c = PointCountColour(w.record.point_count, max_points);
        break;
      case Colouring::kBySourceKeyframe:
        c = KeyframeColour(w.record.source_keyframe);
        break;
      case Colouring::kNone:
        break;
    }
    c.setAlpha(110);
    tints.push_back(c);
  }
  return tints;
}

void HomographyInspector::UpdateTints() {
  canvas_->SetTints(WindowTints());
  QString legend;
  auto swatch = [](const QColor& c, const QString& text) {
    return QStringLiteral(
               "<span style=\"background-color:%1\">&nbsp;&nbsp;&nbsp;</span>&nbsp;%2"
               "&nbsp;&nbsp;")
        .arg(c.name(), text);
  };
  switch (colouring_) {
    case Colouring::kNone:
      break;
    case Colouring::kByRule:
      for (FillRule rule : kAllFillRules) {
        int n = 0;
        for (const InspectedWindow& w : view_.windows) n += w.record.rule == rule ? 1 : 0;
        if (n == 0 && (rule == FillRule::kScaling || rule == FillRule::kNeighbourDepth ||
                       rule == FillRule::kPlaneOnGround || rule == FillRule::kSkyLifted ||
                       rule == FillRule::kGroundNearby || rule == FillRule::kSweptPlane)) {
          continue;
        }
        legend +=
            swatch(RuleColour(rule), QStringLiteral("%1 (%2)").arg(FillRuleName(rule)).arg(n));
      }
      break;
    case Colouring::kByPointCount: {
      int max_points = 0;
      for (const InspectedWindow& w : view_.windows) {
        max_points = std::max(max_points, w.record.point_count);
      }
      legend += swatch(PointCountColour(0, max_points), tr("0 points"));
      legend += swatch(PointCountColour(std::max(1, max_points / 10), max_points),
                       QString::number(std::max(1, max_points / 10)));
      legend += swatch(PointCountColour(max_points, max_points),
                       tr("%1 points (log scale)").arg(max_points));
      break;
    }
    case Colouring::kBySourceKeyframe: {
      std::vector<int> ids;
      for (const InspectedWindow& w : view_.windows) ids.push_back(w.record.source_keyframe);
      std::sort(ids.begin(), ids.end());
      ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
      for (std::size_t i = 0; i < ids.size() && i < 8; ++i) {
        legend +=
            swatch(KeyframeColour(ids[i]), ids[i] < 0 ? tr("none") : tr("keyframe %1").arg(ids[i]));
      }
      if (ids.size() > 8) legend += tr("... (%1 keyframes)").arg(ids.size());
      break;
    }
  }
  legend_->setText(legend);
}

void HomographyInspector::SelectWindow(int window) {
  if (window < -1 || window >= static_cast<int>(view_.windows.size())) window = -1;
  selected_ = window;
  canvas_->SetHighlightedWindow(window);
  UpdateDetails();
  emit WindowSelected(window);
  emit FrustumChanged(ComputeWindowFrustum(view_, window));
}

Eigen::Matrix3d HomographyInspector::DisplayedHomography() const {
  Eigen::Matrix3d h = Eigen::Matrix3d::Constant(std::nan(""));
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      const QVariant value = matrix_->item(r, c)->data(Qt::UserRole);
      if (value.isValid()) h(r, c) = value.toDouble();
    }
  }
  return h;
}

QString HomographyInspector::DetailsText() const { return details_->text(); }

void HomographyInspector::UpdateDetails() {
  if (selected_ < 0) {
    details_->setText(
        view_.windows.empty()
            ? tr("No generated view.")
            : tr("Click a window of the view (%1 windows).").arg(view_.windows.size()));
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) {
        matrix_->item(r, c)->setText(QStringLiteral("-"));
        matrix_->item(r, c)->setData(Qt::UserRole, QVariant());
      }
    }
    source_canvas_->SetImage(cv::Mat());
    return;
  }
  const WindowRecord& r = view_.windows[selected_].record;
  QStringList lines;
  lines << tr("window %1").arg(selected_);
  lines << tr("rectangle: x %1, y %2, %3 x %4 px")
               .arg(r.rect.x)
               .arg(r.rect.y)
               .arg(r.rect.width)
               .arg(r.rect.height);
  lines << tr("points: %1").arg(r.point_count);
  lines << (r.plane_depth_m > 0 ? tr("plane depth: %1 m").arg(r.plane_depth_m, 0, 'f', 2)
                                : tr("plane depth: none"));
  // A plane not facing the camera: fitted to the window's points, or the ground.
  if (r.rule == FillRule::kHomography && r.plane_normal != Eigen::Vector3d::UnitZ()) {
    lines << tr("tilted plane: n (%1, %2, %3), d %4 m")
                 .arg(r.plane_normal.x(), 0, 'f', 3)
                 .arg(r.plane_normal.y(), 0, 'f', 3)
                 .arg(r.plane_normal.z(), 0, 'f', 3)
                 .arg(r.plane_distance_m, 0, 'f', 2);
  }
  lines << tr("rule: %1").arg(FillRuleName(r.rule));
  if (r.source_keyframe >= 0) {
    lines << tr("source: keyframe %1").arg(r.source_keyframe);
    if (r.rule == FillRule::kHomography) {
      lines << tr("distance to patch: %1 m").arg(r.source_distance_m, 0, 'f', 2);
      if (!r.patch_fully_visible) lines << tr("patch partly outside the source image");
      if (r.line_of_sight_points > 0)
        lines << tr("line of sight: %1 map points in the way").arg(r.line_of_sight_points);
    } else {
      lines << tr("direction angle: %1 deg").arg(r.direction_angle_deg, 0, 'f', 2);
    }
  } else {
    lines << tr("source: none");
  }
  if (r.unfilled_pixels > 0) lines << tr("unfilled pixels: %1").arg(r.unfilled_pixels);
  details_->setText(lines.join('\n'));
  for (int row = 0; row < 3; ++row) {
    for (int c = 0; c < 3; ++c) {
      QTableWidgetItem* item = matrix_->item(row, c);
      item->setText(Number(r.homography(row, c), 6));
      item->setData(Qt::UserRole, r.homography(row, c));
      item->setToolTip(Number(r.homography(row, c), 17));
    }
  }

  cv::Mat source =
      keyframe_images_ && r.source_keyframe >= 0 ? keyframe_images_(r.source_keyframe) : cv::Mat();
  if (source.empty()) {
    source_canvas_->SetImage(cv::Mat());
    return;
  }
  // Thumbnail at most 480 px wide with the window's projected outline drawn in.
  const double scale = std::min(1.0, 480.0 / source.cols);
  cv::Mat thumb;
  if (source.channels() == 1) {
    cv::cvtColor(source, thumb, cv::COLOR_GRAY2BGR);
  } else {
    thumb = source.clone();
  }
  if (scale < 1.0) cv::resize(thumb, thumb, cv::Size(), scale, scale, cv::INTER_AREA);
  const auto& outline = view_.windows[selected_].source_outline;
  if (outline.size() >= 2) {
    std::vector<cv::Point> poly;
    constexpr int kShift = 3;  // sub-pixel drawing
    for (const Eigen::Vector2d& p : outline) {
      poly.emplace_back(static_cast<int>(std::lround((p.x() + 0.5) * scale * (1 << kShift))),
                        static_cast<int>(std::lround((p.y() + 0.5) * scale * (1 << kShift))));
    }
    const std::vector<std::vector<cv::Point>> polys = {poly};
    cv::polylines(thumb, polys, true, cv::Scalar(0, 0, 0), 4, cv::LINE_AA, kShift);
    cv::polylines(thumb, polys, true, cv::Scalar(0, 230, 255), 2, cv::LINE_AA, kShift);
  }
  source_canvas_->SetImage(thumb);
}

}  // namespace viewseq::widgets
