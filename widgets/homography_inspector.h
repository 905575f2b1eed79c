#pragma once

#include <QWidget>
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"
#include "engine/mapping/map.h"
#include "engine/synthesis/view_synthesizer.h"
#include "widgets/map_view.h"

class QComboBox;
class QLabel;
class QTableWidget;

namespace viewseq::widgets {

class ViewCanvas;

// The engine's fill rules (engine/synthesis/view_synthesizer.h).
using WindowFillRule = FillRule;
inline const char* WindowFillRuleName(WindowFillRule rule) { return FillRuleName(rule); }

// One window of a generated view as the inspector shows it: the engine's record unchanged
// plus what the inspector draws from it.
struct InspectedWindow {
  WindowRecord record;  // rect, points, plane depth, rule, source keyframe, homography
  // The window's outline in the source keyframe image (pixels, closed polygon through the
  // corners TL, TR, BR, BL and points between them), computed exactly through the record's
  // mapping (SourcePixelOf). Empty when unfilled.
  std::vector<Eigen::Vector2d> source_outline;
  std::vector<int> point_ids;  // map points inside the window's frustum (may be empty)
};

// A generated view with its pose and per-window records.
struct InspectedView {
  cv::Mat image_bgr;
  Camera camera;  // pinhole camera of the generated view
  Rigid3d world_from_cam;
  std::vector<InspectedWindow> windows;
};

// What the map view draws for the selected window (the paper's Fig. 6): the window's
// pyramidal frustum, its points and the virtual plane patch, all in world coordinates.
struct WindowFrustumGeometry {
  bool valid = false;
  int window = -1;
  Eigen::Vector3d apex_in_world = Eigen::Vector3d::Zero();  // camera centre
  // The window's corners (top-left, top-right, bottom-right, bottom-left) at the far depth.
  std::array<Eigen::Vector3d, 4> far_corners_in_world{};
  bool has_plane = false;
  // The virtual plane patch: the window's corners at the plane depth.
  std::array<Eigen::Vector3d, 4> plane_corners_in_world{};
  std::vector<int> point_ids;  // highlighted map points
  int source_keyframe = -1;
};

// Computes the frustum geometry of one window; `far_m` is the frustum length used when the
// window has no plane (and the minimum length otherwise).
WindowFrustumGeometry ComputeWindowFrustum(const InspectedView& view, int window,
                                           double far_m = 30.0);

// What the map view draws for a window (the paper's Fig. 6): the pyramid from the camera
// centre to the far corners, the map points inside it (`points[id]` for each of
// `geometry.point_ids`), and the virtual plane patch when the window has one.
MapOverlay FrustumOverlay(const WindowFrustumGeometry& geometry,
                          const std::vector<Eigen::Vector3d>& points);

// The four corners (TL, TR, BR, BL of the window's outer pixel edges) mapped into the source
// keyframe image through the record's mapping; nullopt when a corner falls behind it.
std::optional<std::array<Eigen::Vector2d, 4>> ProjectedQuadrilateral(const WindowRecord& record,
                                                                     const Camera& source_camera);

// Builds the inspector's view from a generated view: copies every record, computes each
// window's source outline (`samples_per_edge` points per edge) and, with `points` given
// (the map points in world coordinates), the ids of the points inside each window's frustum
// between the synthesis depth limits.
InspectedView MakeInspectedView(const GeneratedView& view, const std::vector<Keyframe>& keyframes,
                                const std::vector<Eigen::Vector3d>* points = nullptr,
                                double near_m = 0.5, double far_m = 200.0,
                                int samples_per_edge = 8);

// Returns the image of a keyframe by id (empty Mat when unknown). Called on the GUI thread.
using KeyframeImageProvider = std::function<cv::Mat(int keyframe_id)>;

// Click a window of the generated view: shows its rectangle, number of points, plane depth,
// fill rule, the source keyframe as a thumbnail with the window's projected quadrilateral
// outlined, and the 3x3 homography; emits the frustum geometry for the map view. A colouring
// choice tints all windows by rule, by number of points or by source keyframe. GUI thread.
class HomographyInspector : public QWidget {
  Q_OBJECT

 public:
  enum class Colouring { kNone, kByRule, kByPointCount, kBySourceKeyframe };

  explicit HomographyInspector(QWidget* parent = nullptr);

  void SetView(InspectedView view, KeyframeImageProvider keyframe_images);
  const InspectedView& view() const { return view_; }
  int SelectedWindow() const { return selected_; }
  Colouring colouring() const { return colouring_; }

  // The homography as displayed in the panel's table (parsed back from the cells' text).
  Eigen::Matrix3d DisplayedHomography() const;
  // The detail lines as displayed ("rectangle", "points", "plane depth", "rule", "source").
  QString DetailsText() const;
  ViewCanvas* viewCanvas() const { return canvas_; }
  ViewCanvas* sourceCanvas() const { return source_canvas_; }
  // Tint colour of each window under the current colouring (empty for kNone).
  std::vector<QColor> WindowTints() const;

 public slots:
  // Selects a window (-1 clears) and updates the panel; emits WindowSelected and
  // FrustumChanged.
  void SelectWindow(int window);
  void SetColouring(viewseq::widgets::HomographyInspector::Colouring colouring);

 signals:
  void WindowSelected(int window);
  void FrustumChanged(const viewseq::widgets::WindowFrustumGeometry& geometry);

 private:
  void UpdateTints();
  void UpdateDetails();

  InspectedView view_;
  KeyframeImageProvider keyframe_images_;
  int selected_ = -1;
  Colouring colouring_ = Colouring::kNone;
  ViewCanvas* canvas_ = nullptr;
  ViewCanvas* source_canvas_ = nullptr;
  QComboBox* colouring_box_ = nullptr;
  QLabel* details_ = nullptr;
  QLabel* legend_ = nullptr;
  QTableWidget* matrix_ = nullptr;
};

}  // namespace viewseq::widgets

Q_DECLARE_METATYPE(viewseq::widgets::WindowFrustumGeometry)
