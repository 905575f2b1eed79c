#include "engine/io/colmap_io.h"

#include <cstring>

#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "tests/engine/io/test_folder.h"

namespace viewseq {
namespace {

// A model with one camera of each supported kind, two images and two points.
ColmapModel ExampleModel() {
  ColmapModel model;
  model.cameras = {
      {1, "SIMPLE_PINHOLE", 640, 480, {500, 320.5, 240.5}},
      {2, "PINHOLE", 640, 480, {500, 501, 320, 240}},
      {3, "SIMPLE_RADIAL", 800, 600, {600, 400.5, 300.5, -0.05}},
      {4, "RADIAL", 800, 600, {600, 400.5, 300.5, -0.05, 0.01}},
      {5, "OPENCV", 752, 480, {458.654, 457.296, 367.715, 248.875, -0.28, 0.07, 2e-4, 1.8e-5}},
  };
  ColmapImage a;
  a.id = 7;
  a.cam_from_world = Rigid3d(Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2), Eigen::Vector3d(1, -2, 0.5));
  a.camera_id = 5;
  a.name = "seq/0001.png";
  a.points2d = {{Eigen::Vector2d(10.25, 20.5), 3}, {Eigen::Vector2d(100, 200), -1}};
  ColmapImage b;
  b.id = 9;
  b.camera_id = 2;
  b.name = "seq/0002.png";
  b.points2d = {{Eigen::Vector2d(1.0 / 3.0, 7), 3}, {Eigen::Vector2d(5, 6), 11}};
  model.images = {a, b};
  ColmapPoint3D p;
  p.id = 3;
  p.xyz = Eigen::Vector3d(1.0 / 7.0, 2, 3);
  p.r = 1;
  p.g = 2;
  p.b = 255;
  p.error = 0.25;
  p.track = {{7, 0}, {9, 0}};
  ColmapPoint3D q;
  q.id = 11;
  q.xyz = Eigen::Vector3d(-1, 0, 8);
  q.track = {{9, 1}};
  model.points = {p, q};
  return model;
}

void ExpectSameModel(const ColmapModel& a, const ColmapModel& b) {
  ASSERT_EQ(a.cameras.size(), b.cameras.size());
  for (std::size_t i = 0; i < a.cameras.size(); ++i) {
    EXPECT_EQ(a.cameras[i].id, b.cameras[i].id);
    EXPECT_EQ(a.cameras[i].model, b.cameras[i].model);
    EXPECT_EQ(a.cameras[i].width, b.cameras[i].width);
    EXPECT_EQ(a.cameras[i].params, b.cameras[i].params);
  }
  ASSERT_EQ(a.images.size(), b.images.size());
  for (std::size_t i = 0; i < a.images.size(); ++i) {
    EXPECT_EQ(a.images[i].id, b.images[i].id);
    EXPECT_EQ(a.images[i].name, b.images[i].name);
    EXPECT_EQ(a.images[i].camera_id, b.images[i].camera_id);
    EXPECT_LT((a.images[i].cam_from_world.rotation.coeffs() -
               b.images[i].cam_from_world.rotation.coeffs())
                  .norm(),
              1e-15);
    EXPECT_EQ(a.images[i].cam_from_world.translation, b.images[i].cam_from_world.translation);
    ASSERT_EQ(a.images[i].points2d.size(), b.images[i].points2d.size());
    for (std::size_t k = 0; k < a.images[i].points2d.size(); ++k) {
      EXPECT_EQ(a.images[i].points2d[k].xy, b.images[i].points2d[k].xy);
      EXPECT_EQ(a.images[i].points2d[k].point3d_id, b.images[i].points2d[k].point3d_id);
    }
  }
  ASSERT_EQ(a.points.size(), b.points.size());
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    EXPECT_EQ(a.points[i].id, b.points[i].id);
    EXPECT_EQ(a.points[i].xyz, b.points[i].xyz);
    EXPECT_EQ(a.points[i].b, b.points[i].b);
    EXPECT_EQ(a.points[i].error, b.points[i].error);
    ASSERT_EQ(a.points[i].track.size(), b.points[i].track.size());
    for (std::size_t k = 0; k < a.points[i].track.size(); ++k) {
      EXPECT_EQ(a.points[i].track[k].image_id, b.points[i].track[k].image_id);
      EXPECT_EQ(a.points[i].track[k].point2d_index, b.points[i].track[k].point2d_index);
    }
  }
}

TEST(Colmap, TextAndBinaryModelsReadBackAsWritten) {
  TestFolder folder;
  const ColmapModel model = ExampleModel();
  WriteColmapModel(model, folder / "text", false);
  WriteColmapModel(model, folder / "binary", true);
  EXPECT_TRUE(IsColmapModel(folder / "text"));
  EXPECT_TRUE(IsColmapModel(folder / "binary"));
  ExpectSameModel(ReadColmapModel(folder / "text"), model);
  ExpectSameModel(ReadColmapModel(folder / "binary"), model);
}

template <typename T>
void Put(std::string* out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out->append(bytes, sizeof(T));
}

TEST(Colmap, ReadsBinaryFilesLaidOutAsColmapWritesThem) {
  // Written here byte by byte after COLMAP's ReadCamerasBinary / ReadImagesBinary /
  // ReadPoints3DBinary, not with the writer under test.
  std::string cameras, images, points;
  Put<std::uint64_t>(&cameras, 1);
  Put<std::uint32_t>(&cameras, 4);    // camera_id
  Put<std::int32_t>(&cameras, 1);     // PINHOLE
  Put<std::uint64_t>(&cameras, 320);  // width
  Put<std::uint64_t>(&cameras, 240);  // height
  for (double p : {250.0, 251.0, 160.5, 120.5}) Put<double>(&cameras, p);
  Put<std::uint64_t>(&images, 1);
  Put<std::uint32_t>(&images, 2);  // image_id
  for (double q : {1.0, 0.0, 0.0, 0.0, 0.5, -0.25, 2.0}) Put<double>(&images, q);
  Put<std::uint32_t>(&images, 4);  // camera_id
  images += std::string("a.jpg") + '\0';
  Put<std::uint64_t>(&images, 2);
  Put<double>(&images, 10.5);
  Put<double>(&images, 20.5);
  Put<std::uint64_t>(&images, 77);
  Put<double>(&images, 1);
  Put<double>(&images, 2);
  Put<std::uint64_t>(&images, ~std::uint64_t{0});  // kInvalidPoint3DId
  Put<std::uint64_t>(&points, 1);
  Put<std::uint64_t>(&points, 77);
  for (double x : {0.5, -0.25, 8.0}) Put<double>(&points, x);
  for (std::uint8_t c : {10, 20, 30}) Put<std::uint8_t>(&points, c);
  Put<double>(&points, 0.5);
  Put<std::uint64_t>(&points, 1);
  Put<std::uint32_t>(&points, 2);
  Put<std::uint32_t>(&points, 0);
  const ColmapModel model = ParseColmapBinary(cameras, images, points, "m");
  ASSERT_EQ(model.cameras.size(), 1u);
  EXPECT_EQ(model.cameras[0].model, "PINHOLE");
  EXPECT_EQ(model.cameras[0].height, 240);
  ASSERT_EQ(model.images.size(), 1u);
  EXPECT_EQ(model.images[0].name, "a.jpg");
  EXPECT_EQ(model.images[0].cam_from_world.translation, Eigen::Vector3d(0.5, -0.25, 2));
  ASSERT_EQ(model.images[0].points2d.size(), 2u);
  EXPECT_EQ(model.images[0].points2d[0].point3d_id, 77);
  EXPECT_EQ(model.images[0].points2d[1].point3d_id, -1);
  ASSERT_EQ(model.points.size(), 1u);
  EXPECT_EQ(model.points[0].g, 20);
  EXPECT_EQ(model.points[0].track[0].image_id, 2u);

  // A count the file cannot hold is refused before it is allocated.
  std::string huge;
  Put<std::uint64_t>(&huge, 4000000000000ull);
  const InputError e = CatchInputError([&] { ParseColmapBinary(huge, images, points, "m"); });
  EXPECT_NE(std::string(e.what()).find("declares 4000000000000 records"), std::string::npos)
      << e.what();
  EXPECT_EQ(e.field(), "num_cameras");
  // A truncated file names what it ends in.
  const InputError cut = CatchInputError(
      [&] { ParseColmapBinary(cameras, images.substr(0, images.size() - 3), points, "m"); });
  EXPECT_EQ(cut.field(), "POINTS2D");
}

TEST(Colmap, BadTextIsRefusedWithFileLineAndField) {
  const std::string images = "1 1 0 0 0 0 0 0 1 a.png\n\n";
  auto refused = [&](const std::string& cameras, const std::string& imgs,
                     const std::string& points) {
    return CatchInputError([&] { ParseColmapText(cameras, imgs, points, "m"); });
  };
  InputError e = refused("# c\n1 PINHOLE_X 640 480 1 2 3 4\n", images, "");
  EXPECT_EQ(e.field(), "MODEL");
  EXPECT_EQ(e.line(), 2);
  e = refused("1 PINHOLE 640 480 1 2 3\n", images, "");
  EXPECT_EQ(e.field(), "PARAMS");
  EXPECT_NE(std::string(e.what()).find("PINHOLE has 4 parameters, found 3"), std::string::npos);
  e = refused("1 PINHOLE 640 480 1 2 3 nan\n", images, "");
  EXPECT_EQ(e.field(), "PARAMS");
  e = refused("1 PINHOLE 640 480 1 2 3 4\n", "1 1 0 0 0 0 0 0 2 a.png\n\n", "");
  EXPECT_EQ(e.field(), "CAMERA_ID");
  e = refused("1 PINHOLE 640 480 1 2 3 4\n", "1 0 0 0 0 0 0 0 1 a.png\n\n", "");
  EXPECT_EQ(e.field(), "QW");
  e = refused("1 PINHOLE 640 480 1 2 3 4\n", "1 1 0 0 0 0 0 0 1 a.png\n1 2\n", "");
  EXPECT_EQ(e.field(), "POINTS2D");
  EXPECT_EQ(e.line(), 2);
  e = refused("1 PINHOLE 640 480 1 2 3 4\n", "1 1 0 0 0 0 0 0 1 a.png\n1 2 5\n", "");
  EXPECT_EQ(e.field(), "POINTS2D");  // point 5 is not in points3D.txt
  e = refused("1 PINHOLE 640 480 1 2 3 4\n", images, "5 0 0 1 0 0 0 0 1 0\n");
  EXPECT_EQ(e.field(), "TRACK");  // image 1 has no 2D point 0
  EXPECT_NE(std::string(e.file()).find("points3D.txt"), std::string::npos);
  e = refused("1 PINHOLE 640 480 1 2 3 4\n", images, "5 0 0 1 0 0 300 0\n");
  EXPECT_EQ(e.field(), "B");
}

TEST(Colmap, CamerasConvertWithTheHalfPixelOffsetAndUnsupportedModelsAreNamed) {
  const ColmapModel model = ExampleModel();
  // COLMAP's pixel centres are at +0.5: its cx 320.5 is this program's 320.
  const Camera simple = ColmapCameraToCamera(model.cameras[0], "cameras.txt");
  EXPECT_EQ(simple.fx(), 500);
  EXPECT_EQ(simple.fy(), 500);
  EXPECT_EQ(simple.cx(), 320);
  EXPECT_EQ(simple.cy(), 240);
  EXPECT_FALSE(simple.HasDistortion());
  const Camera radial = ColmapCameraToCamera(model.cameras[3], "cameras.txt");
  EXPECT_EQ(radial.k1(), -0.05);
  EXPECT_EQ(radial.k2(), 0.01);
  const Camera opencv = ColmapCameraToCamera(model.cameras[4], "cameras.txt");
  EXPECT_EQ(opencv.p1(), 2e-4);
  EXPECT_DOUBLE_EQ(opencv.cx(), 367.215);
  // A point projected with COLMAP's OPENCV formula lands 0.5 px right and down of ours.
  const Eigen::Vector3d x(0.3, -0.2, 2.0);
  const double a = x.x() / x.z(), b = x.y() / x.z(), r2 = a * a + b * b;
  const auto& p = model.cameras[4].params;
  const double radial_factor = 1 + p[4] * r2 + p[5] * r2 * r2;
  const double ad = a * radial_factor + 2 * p[6] * a * b + p[7] * (r2 + 2 * a * a);
  const double bd = b * radial_factor + p[6] * (r2 + 2 * b * b) + 2 * p[7] * a * b;
  const Eigen::Vector2d colmap_pixel(p[0] * ad + p[2], p[1] * bd + p[3]);
  EXPECT_LT((PixelToColmap(*opencv.Project(x)) - colmap_pixel).norm(), 1e-9);
  // And back: the camera written for COLMAP is the one read.
  const ColmapCamera back = CameraToColmapCamera(opencv, 3);
  EXPECT_EQ(back.model, "OPENCV");
  EXPECT_EQ(ColmapCameraToCamera(back, ""), opencv);
  EXPECT_EQ(CameraToColmapCamera(simple, 1).model, "PINHOLE");

  ColmapCamera fisheye{8, "OPENCV_FISHEYE", 640, 480, {1, 1, 1, 1, 0, 0, 0, 0}};
  const InputError e =
      CatchInputError([&] { ColmapCameraToCamera(fisheye, "sparse/0/cameras.txt"); });
  EXPECT_EQ(e.field(), "MODEL");
  EXPECT_NE(std::string(e.what()).find("OPENCV_FISHEYE cannot be represented"), std::string::npos);
  EXPECT_NE(std::string(e.what()).find("sparse/0/cameras.txt"), std::string::npos);
  EXPECT_THROW(CameraToColmapCamera(Camera::Equirectangular(64, 32), 1), InputError);
}

TEST(Colmap, AFolderWithoutModelFilesIsRefused) {
  TestFolder folder;
  WriteFileAtomically(folder / "cameras.txt", std::string("1 PINHOLE 640 480 1 1 1 1\n"));
  EXPECT_FALSE(IsColmapModel(folder.path()));
  EXPECT_THROW(ReadColmapModel(folder / "missing"), InputError);
}

}  // namespace
}  // namespace viewseq
