#pragma once

#include <QWidget>
#include <array>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "engine/geometry/camera.h"
#include "engine/geometry/rigid3d.h"

class QComboBox;
class QLabel;
class QTableWidget;

namespace viewseq::widgets {

class ViewCanvas;

// How a window of a generated view was filled (mirrors the synthesis records).
enum class WindowFillRule {
  kHomography,  // points inside the frustum: plane at their mean depth, warped by homography
  kRotation,    // no points (sky): copied by a rotation-only mapping from a similar direction
  kUnfilled,    // neither was possible
};
const char* WindowFillRuleName(WindowFillRule rule);

// One window of a generated view as the inspector shows it.
struct InspectedWindow {
  cv::Rect rect;  // in the generated view, pixels
  int point_count = 0;
  double plane_depth_m = 0;  // mean depth of the points (kHomography only)
  WindowFillRule rule = WindowFillRule::kUnfilled;
  int source_keyframe = -1;  // keyframe id of the source image, -1 when unfilled
  // Maps homogeneous pixels of the generated view to pixels of the source image.
  Eigen::Matrix3d source_from_view = Eigen::Matrix3d::Identity();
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

// The window's rectangle mapped into the source image (corners TL, TR, BR, BL).
std::array<Eigen::Vector2d, 4> ProjectedQuadrilateral(const InspectedWindow& window);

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
