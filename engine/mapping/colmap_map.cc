#include "engine/mapping/colmap_map.h"

#include <algorithm>
#include <map>
#include <numeric>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "engine/core/error.h"
#include "engine/core/log.h"
#include "engine/io/dataset_io.h"
#include "engine/io/image_size.h"
#include "engine/mapping/map_io.h"

namespace viewseq {
namespace fs = std::filesystem;
namespace {

// The model's images in name order (the sequence order of most captures).
std::vector<const ColmapImage*> ImagesByName(const ColmapModel& model) {
  std::vector<const ColmapImage*> images;
  for (const ColmapImage& image : model.images) images.push_back(&image);
  std::sort(images.begin(), images.end(),
            [](const ColmapImage* a, const ColmapImage* b) { return a->name < b->name; });
  return images;
}

std::string CamerasFile(const fs::path& model_dir) {
  std::error_code error;
  return (model_dir /
          (fs::is_regular_file(model_dir / "cameras.txt", error) ? "cameras.txt" : "cameras.bin"))
      .string();
}

}  // namespace

Map MapFromColmap(const ColmapModel& model, const Dataset& dataset, const fs::path& model_dir) {
  const auto images = ImagesByName(model);
  if (images.size() != dataset.frames.size()) {
    throw InputError(dataset.root.string(), 0, "frames",
                     "has " + std::to_string(dataset.frames.size()) + " frames for " +
                         std::to_string(images.size()) + " images of the COLMAP model");
  }
  Map map;
  std::map<std::uint32_t, int> keyframe_of_image;
  for (std::size_t i = 0; i < images.size(); ++i) {
    Keyframe k;
    k.id = dataset.frames[i].index;
    k.timestamp = dataset.frames[i].timestamp;
    k.world_from_cam = images[i]->world_from_cam();
    k.image_path = dataset.frames[i].image_path;
    k.camera = dataset.CameraOf(static_cast<int>(i));
    keyframe_of_image[images[i]->id] = static_cast<int>(i);
    map.keyframes.push_back(k);
  }
  for (const ColmapPoint3D& p : model.points) {
    MapPoint point;
    point.point_in_world = p.xyz;
    point.r = p.r;
    point.g = p.g;
    point.b = p.b;
    point.observations = static_cast<int>(p.track.size());
    map.points.push_back(point);
  }
  map.dataset_root = dataset.root;
  map.bucket_size_m = 0.5;
  map.provenance = {{"method", "colmap"},
                    {"dataset", dataset.root.string()},
                    {"dataset_name", dataset.name},
                    {"colmap_model", fs::absolute(model_dir).string()},
                    {"frames", static_cast<int>(images.size())}};
  map.id = ProvenanceId(map.provenance);
  // The reprojection error of the model's own observations, in this program's camera model.
  std::vector<double> errors;
  for (const ColmapPoint3D& p : model.points) {
    for (const ColmapTrackElement& t : p.track) {
      const int k = keyframe_of_image.at(t.image_id);
      const Keyframe& keyframe = map.keyframes[static_cast<std::size_t>(k)];
      const auto pixel = keyframe.camera.Project(keyframe.world_from_cam.Inverse() * p.xyz);
      const ColmapImage* image = images[static_cast<std::size_t>(k)];
      const Eigen::Vector2d observed = PixelFromColmap(image->points2d[t.point2d_index].xy);
      if (pixel) errors.push_back((*pixel - observed).norm());
    }
  }
  nlohmann::json report = {{"method", "colmap"},
                           {"dataset", dataset.root.string()},
                           {"metric_scale", false},
                           {"scale_source", "given"},
                           {"frames", static_cast<int>(images.size())},
                           {"keyframes", static_cast<int>(images.size())},
                           {"points", static_cast<int>(map.points.size())},
                           {"warnings", nlohmann::json::array()}};
  if (!errors.empty()) {
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    report["figures"] = {{"reprojection_median_px", errors[errors.size() / 2]}};
  }
  map.report = report;
  return map;
}

ColmapImportReport ImportColmap(const fs::path& model_dir, const fs::path& images_dir,
                                const fs::path& out, const fs::path& map_out,
                                const Progress& progress) {
  const ColmapModel model = ReadColmapModel(model_dir);
  const std::string cameras_file = CamerasFile(model_dir);
  if (model.images.empty()) {
    throw InputError((model_dir / "images.txt").string(), 0, "IMAGE_ID", "the model has no image");
  }
  const auto images = ImagesByName(model);
  // One camera for the dataset: every image's camera must have the same intrinsics.
  const ColmapCamera* first = model.FindCamera(images.front()->camera_id);
  const Camera camera = ColmapCameraToCamera(*first, cameras_file);
  for (const ColmapImage* image : images) {
    const ColmapCamera* c = model.FindCamera(image->camera_id);
    if (!(ColmapCameraToCamera(*c, cameras_file) == camera)) {
      throw InputError(cameras_file, 0, "CAMERA_ID",
                       "image '" + image->name + "' uses camera " + std::to_string(c->id) +
                           ", whose intrinsics differ from camera " + std::to_string(first->id) +
                           "'s; a dataset holds one camera (undistort the model with colmap "
                           "image_undistorter or split it)");
    }
    const fs::path path = images_dir / image->name;
    std::error_code error;
    if (!fs::is_regular_file(path, error)) {
      throw InputError(path.string(), 0, "NAME",
                       "image " + std::to_string(image->id) + " of the model is missing");
    }
    if (const auto size = ReadImageSize(path)) {
      if (size->width != camera.width() || size->height != camera.height()) {
        throw InputError(path.string(), 0, "size",
                         "the image is " + std::to_string(size->width) + "x" +
                             std::to_string(size->height) + " but its camera " +
                             std::to_string(c->id) + " is " + std::to_string(camera.width()) + "x" +
                             std::to_string(camera.height()));
      }
    }
  }
  DatasetWriterOptions options;
  options.camera = camera;
  options.provenance_json = nlohmann::json({{"import", "colmap"},
                                            {"model", fs::absolute(model_dir).string()},
                                            {"images", fs::absolute(images_dir).string()}})
                                .dump();
  DatasetWriter writer(out, options);
  for (std::size_t i = 0; i < images.size(); ++i) {
    progress.Update(0.9 * static_cast<double>(i) / images.size(), "importing images");
    const fs::path path = images_dir / images[i]->name;
    cv::Mat image = cv::imread(path.string(), cv::IMREAD_COLOR);
    if (image.empty()) throw InputError(path.string(), 0, "image", "cannot be read or decoded");
    if (image.cols != camera.width() || image.rows != camera.height()) {
      throw InputError(path.string(), 0, "size", "differs from its camera's");
    }
    DatasetWriterFrame frame;
    frame.timestamp = static_cast<double>(i);
    frame.image = image;
    frame.world_from_cam_truth = images[i]->world_from_cam();
    writer.AddFrame(frame);
  }
  const Dataset dataset = writer.Finish();
  ColmapImportReport report;
  report.images = static_cast<int>(images.size());
  report.points = static_cast<int>(model.points.size());
  report.camera = camera.ToString();
  if (!map_out.empty()) {
    progress.Update(0.95, "writing map");
    SaveMap(MapFromColmap(model, dataset, model_dir), map_out);
  }
  progress.Update(1.0, "done");
  return report;
}

ColmapModel ColmapFromMap(const Map& map, int* points_without_view) {
  ColmapModel model;
  std::vector<std::uint32_t> camera_of_keyframe;
  std::vector<Camera> distinct;  // compared as this program's cameras (no +-0.5 round trip)
  for (const Keyframe& k : map.keyframes) {
    const auto found = std::find(distinct.begin(), distinct.end(), k.camera);
    std::uint32_t id = static_cast<std::uint32_t>(found - distinct.begin()) + 1;
    if (found == distinct.end()) {
      distinct.push_back(k.camera);
      model.cameras.push_back(CameraToColmapCamera(k.camera, id));
    }
    camera_of_keyframe.push_back(id);
  }
  std::vector<Rigid3d> cam_from_world;
  for (std::size_t i = 0; i < map.keyframes.size(); ++i) {
    const Keyframe& k = map.keyframes[i];
    ColmapImage image;
    image.id = static_cast<std::uint32_t>(i + 1);
    image.cam_from_world = k.world_from_cam.Inverse();
    image.camera_id = camera_of_keyframe[i];
    fs::path name = k.image_path;
    if (!map.dataset_root.empty()) {
      const fs::path relative = k.image_path.lexically_relative(map.dataset_root);
      if (!relative.empty() && *relative.begin() != "..") name = relative;
    }
    image.name = name.generic_string();
    model.images.push_back(image);
    cam_from_world.push_back(image.cam_from_world);
  }
  int unseen = 0;
  std::int64_t next_id = 1;
  for (const MapPoint& p : map.points) {
    struct View {
      double distance;
      std::size_t keyframe;
      Eigen::Vector2d pixel;
    };
    std::vector<View> views;
    for (std::size_t i = 0; i < map.keyframes.size(); ++i) {
      const Camera& camera = map.keyframes[i].camera;
      const Eigen::Vector3d in_cam = cam_from_world[i] * p.point_in_world;
      const auto pixel = camera.Project(in_cam);
      if (!pixel || !camera.IsInside(*pixel)) continue;
      views.push_back({in_cam.norm(), i, *pixel});
    }
    if (views.empty()) {
      ++unseen;
      continue;
    }
    const std::size_t keep =
        std::min(views.size(), static_cast<std::size_t>(std::max(2, p.observations)));
    std::partial_sort(views.begin(), views.begin() + static_cast<std::ptrdiff_t>(keep), views.end(),
                      [](const View& a, const View& b) {
                        return a.distance < b.distance ||
                               (a.distance == b.distance && a.keyframe < b.keyframe);
                      });
    views.resize(keep);
    std::sort(views.begin(), views.end(),
              [](const View& a, const View& b) { return a.keyframe < b.keyframe; });
    ColmapPoint3D point;
    point.id = next_id++;
    point.xyz = p.point_in_world;
    point.r = p.r;
    point.g = p.g;
    point.b = p.b;
    for (const View& v : views) {
      ColmapImage& image = model.images[v.keyframe];
      ColmapTrackElement t;
      t.image_id = image.id;
      t.point2d_index = static_cast<std::uint32_t>(image.points2d.size());
      image.points2d.push_back({PixelToColmap(v.pixel), point.id});
      point.track.push_back(t);
    }
    model.points.push_back(std::move(point));
  }
  if (points_without_view) *points_without_view = unseen;
  return model;
}

}  // namespace viewseq
