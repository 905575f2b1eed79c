// The Routes dock's property panel with synthetic input events: a vertex clicked on the map
// shows its heading; a heading typed there turns the route after the vertex about it (the
// locations face the new way), one undo step; the last vertex turns about the one before it;
// a route that is not editable shows its heading read-only.
#include <vtk_glew.h>
// clang-format off
#include "widgets/route_list_panel.h"
// clang-format on

#include <QDoubleSpinBox>
#include <QHBoxLayout>
#include <QtTest>
#include <cmath>

#include "tests/widgets/widget_test_support.h"
#include "widgets/map_view.h"
#include "widgets/route_document.h"
#include "widgets/route_editor.h"

namespace viewseq::widgets {

class RoutePropertiesTest : public QObject {
  Q_OBJECT

 private:
  std::unique_ptr<QWidget> window_;
  MapView* view_ = nullptr;
  RouteDocument* doc_ = nullptr;
  RouteEditor* editor_ = nullptr;

  QPoint At(const Eigen::Vector2d& p) const {
    const auto q = view_->ProjectToWidget(Eigen::Vector3d(p.x(), p.y(), 0));
    return q ? q->toPoint() : QPoint(-1, -1);
  }
  QDoubleSpinBox* Box(const QString& accessible_name) const {
    for (auto* box : window_->findChildren<QDoubleSpinBox*>()) {
      if (box->accessibleName() == accessible_name) return box;
    }
    return nullptr;
  }
  // Types into a spin box as a user would: select all, the text, Enter.
  static void TypeInto(QDoubleSpinBox* box, const QString& text) {
    box->setFocus();
    QTest::keyClick(box, Qt::Key_A, Qt::ControlModifier);
    QTest::keyClicks(box, text);
    QTest::keyClick(box, Qt::Key_Return);
  }
  static bool Near(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - b).norm() < 1e-6;
  }

 private slots:
  void init() {
    window_ = std::make_unique<QWidget>();
    auto* layout = new QHBoxLayout(window_.get());
    view_ = new MapView(window_.get());
    view_->setFixedSize(500, 400);
    doc_ = new RouteDocument(window_.get());
    editor_ = new RouteEditor(view_, doc_, window_.get());
    layout->addWidget(view_);
    layout->addWidget(new RouteListPanel(doc_, editor_, window_.get()));
    connect(doc_, &RouteDocument::RoutesChanged, view_,
            [this] { view_->SetRoutes(doc_->SceneRoutes()); });
    window_->show();
    QVERIFY(QTest::qWaitForWindowExposed(window_.get()));
    MapScene scene;
    scene.truth_trajectory = {{-40, -40, 0}, {40, 40, 0}};  // sets the extent
    view_->SetScene(scene, true);
  }
  void cleanup() { window_.reset(); }

  void TypedHeadingTurnsTheRouteAfterTheVertexAndUndoes() {
    const std::vector<Eigen::Vector2d> drawn = {{0, 0}, {20, 0}, {20, 20}};
    const int id = doc_->AddRoute(QStringLiteral("r"), drawn, 5);
    QDoubleSpinBox* heading = Box(QStringLiteral("Vertex heading"));
    QVERIFY(heading);
    QVERIFY(!heading->isEnabled());  // nothing selected
    // Click the middle vertex: its heading is the segment leaving it, north (90 degrees).
    QTest::mouseClick(view_, Qt::LeftButton, {}, At(drawn[1]));
    QCOMPARE(editor_->selected_vertex(), 1);
    QVERIFY(heading->isEnabled() && heading->isVisible());
    QCOMPARE(heading->value(), 90.0);
    const int steps = doc_->undo_stack()->count();
    TypeInto(heading, QStringLiteral("45"));
    const StudioRoute& r = *doc_->Find(id);
    QVERIFY(Near(r.vertices[0], drawn[0]));
    QVERIFY(Near(r.vertices[1], drawn[1]));
    QVERIFY(Near(r.vertices[2], Eigen::Vector2d(20 + 20 / std::sqrt(2.0), 20 / std::sqrt(2.0))));
    QCOMPARE(doc_->undo_stack()->count(), steps + 1);
    // The locations after the vertex face the new heading.
    const std::vector<SceneLocation> placed = PlaceRouteLocations(r.vertices, r.spacing_m);
    QVERIFY(std::abs(placed.back().heading_rad - M_PI / 4) < 1e-9);
    QCOMPARE(editor_->selected_vertex(), 1);
    QCOMPARE(heading->value(), 45.0);
    // Ctrl+Z on the map takes it back, and the panel shows the old heading.
    view_->setFocus();
    doc_->undo_stack()->undo();
    QCOMPARE(doc_->Find(id)->vertices, drawn);
    QCOMPARE(heading->value(), 90.0);

    // The first vertex heads east; the last one has the heading of the segment arriving at
    // it, and typing one there turns the last vertex about the one before it.
    QTest::mouseClick(view_, Qt::LeftButton, {}, At(drawn[0]));
    QCOMPARE(heading->value(), 0.0);
    QTest::mouseClick(view_, Qt::LeftButton, {}, At(drawn[2]));
    QCOMPARE(editor_->selected_vertex(), 2);
    QCOMPARE(heading->value(), 90.0);
    TypeInto(heading, QStringLiteral("-90"));
    QVERIFY(Near(doc_->Find(id)->vertices[2], Eigen::Vector2d(20, -20)));
    QVERIFY(Near(doc_->Find(id)->vertices[1], drawn[1]));
    doc_->undo_stack()->undo();
    QCOMPARE(doc_->Find(id)->vertices, drawn);
  }

  void HeadingOfARouteThatIsNotEditableIsReadOnly() {
    StudioRoute reference;
    reference.id = 1;
    reference.name = QStringLiteral("acquisition");
    reference.vertices = {{0, 0}, {0, 30}};
    reference.editable = false;
    doc_->Reset({reference});
    editor_->Select(1, 0);
    QDoubleSpinBox* heading = Box(QStringLiteral("Vertex heading"));
    QCOMPARE(heading->value(), 90.0);
    QVERIFY(!heading->isEnabled());
  }
};

}  // namespace viewseq::widgets

VIEWSEQ_WIDGET_TEST_MAIN(viewseq::widgets::RoutePropertiesTest)

#include "route_properties_test.moc"
