#pragma once

#include <QString>
#include <vector>

#include <Eigen/Core>

namespace viewseq {
struct Dataset;
struct Map;
}  // namespace viewseq

namespace viewseq::widgets {

// Linked browsing between the map and the acquisition images, as plain data (ImageBrowser
// shows it; mainwindow_browse.cc fills it). Pure functions, callable on any thread.

// One frame of the acquisition run, in time order.
struct RunFrame {
  int id = 0;  // the dataset frame index (a keyframe's id is the frame it came from)
  double timestamp = 0;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Vector3d forward = Eigen::Vector3d::UnitX();  // the camera's viewing direction
  QString image_path;
};

// Where a map point appears in an image that observes it.
struct PointSighting {
  int frame_id = 0;
  double distance_m = 0;
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();
  QString image_path;
};

// The acquisition run: the dataset's frames with an image, placed at the map's estimated pose
// of their keyframe, else at their ground truth, else at their odometry (frames with none are
// left out); without a dataset the map's keyframes. Either may be null.
std::vector<RunFrame> AcquisitionRun(const Dataset* dataset, const Map* map);

// The keyframes of `map` that see a point: in front of the camera and inside its image,
// nearest first, at most `max(2, observations)` of them (the map keeps no per-point
// observations; the same rule as its COLMAP export) and never more than `limit`.
std::vector<PointSighting> KeyframesSeeing(const Map& map, const Eigen::Vector3d& point_in_world,
                                           int observations, int limit = 12);

}  // namespace viewseq::widgets
