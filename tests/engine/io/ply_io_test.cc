#include "engine/io/ply_io.h"

#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "tests/engine/io/test_folder.h"
#include "tests/memory_cap.h"

namespace viewseq {
namespace {

PointCloud SampleCloud(bool colors) {
  PointCloud cloud;
  for (int i = 0; i < 100; ++i) {
    cloud.positions.emplace_back(0.25 * i, -1.5 * i, 1000.0 + i);
    if (colors) {
      cloud.colors.push_back({static_cast<std::uint8_t>(i), static_cast<std::uint8_t>(2 * i),
                              static_cast<std::uint8_t>(255 - i)});
    }
  }
  return cloud;
}

TEST(Ply, BinaryRoundTripWithAndWithoutColours) {
  TestFolder folder;
  for (bool colors : {true, false}) {
    const PointCloud cloud = SampleCloud(colors);
    WritePly(folder / "c.ply", cloud);
    const std::string bytes = ReadFileToString(folder / "c.ply");
    EXPECT_EQ(bytes.substr(0, 36), "ply\nformat binary_little_endian 1.0\n");
    const PointCloud back = ReadPly(folder / "c.ply");
    ASSERT_EQ(back.positions.size(), cloud.positions.size());
    EXPECT_EQ(back.HasColors(), colors);
    for (std::size_t i = 0; i < cloud.positions.size(); ++i) {
      // Stored as float: relative precision 6e-8.
      EXPECT_LT((back.positions[i] - cloud.positions[i]).norm(), 1e-4);
      if (colors) {
        EXPECT_EQ(back.colors[i], cloud.colors[i]);
      }
    }
  }
}

TEST(Ply, ReadsAsciiWithExtraPropertiesAndFaces) {
  TestFolder folder;
  WriteFileAtomically(folder / "a.ply", std::string("ply\nformat ascii 1.0\ncomment hi\n"
                                                    "element vertex 2\nproperty double x\n"
                                                    "property double y\nproperty double z\n"
                                                    "property float nx\nproperty uchar red\n"
                                                    "property uchar green\nproperty uchar blue\n"
                                                    "element face 1\n"
                                                    "property list uchar int vertex_indices\n"
                                                    "end_header\n"
                                                    "1 2 3 0.5 10 20 30\n4 5 6 0.5 40 50 60\n"
                                                    "3 0 1 1\n"));
  const PointCloud cloud = ReadPly(folder / "a.ply");
  ASSERT_EQ(cloud.positions.size(), 2u);
  EXPECT_EQ(cloud.positions[1], Eigen::Vector3d(4, 5, 6));
  EXPECT_EQ(cloud.colors[0], (PointColor{10, 20, 30}));
}

TEST(Ply, RefusesMalformedInput) {
  TestFolder folder;
  const auto file = folder / "bad.ply";
  auto expect = [&](const std::string& content, int line, const std::string& field,
                    const std::string& words) {
    WriteFileAtomically(file, content);
    const InputError error = CatchInputError([&] { ReadPly(file); });
    EXPECT_EQ(error.file(), file.string());
    EXPECT_EQ(error.line(), line) << error.what();
    EXPECT_EQ(error.field(), field) << error.what();
    EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
  };
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  expect("PLY\n", 1, "magic", "not a PLY file");
  expect("ply\nformat binary_big_endian 1.0\nelement vertex 1\n" + xyz + "end_header\n", 2,
         "format", "not supported");
  expect(
      "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "end_header\n1 2\n",
      3, "vertex.z", "property is missing");
  expect("ply\nformat ascii 1.0\nelement vertex 3\n" + xyz + "end_header\n1 2 3\n4 5 6\n", 10,
         "vertex", "file ends after 2 of 3 vertices");
  expect("ply\nformat ascii 1.0\nelement vertex 1\n" + xyz + "end_header\n1 nan 3\n", 8, "vertex.y",
         "not a finite number");
  expect("ply\nformat binary_little_endian 1.0\nelement vertex 2\n" + xyz + "end_header\n" +
             std::string(12, '\0'),
         0, "vertex", "file ends after 1 of 2 vertices");
  expect("ply\nformat ascii 1.0\nelement vertex 1\n" + xyz, 6, "end_header", "no 'end_header'");
  expect("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\n", 4, "property x",
         "unknown type 'quad'");
}

TEST(Ply, AHugeDeclaredVertexCountTakesNoMemoryBeforeTheBodyIsChecked) {
  // Issue 18, defect 3: 2e9 vertices declared over a two-line body was std::bad_alloc (the
  // reserve came before the body was read). Now the count is bounded by the body's size.
  TestFolder folder;
  const auto file = folder / "huge.ply";
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  for (const std::string format : {"ascii", "binary_little_endian"}) {
    WriteFileAtomically(file, "ply\nformat " + format + " 1.0\nelement vertex 2000000000\n" + xyz +
                                  "end_header\n" +
                                  (format == "ascii" ? "1 2 3\n4 5 6\n" : std::string(24, '\0')));
    InputError error("");
    {
      const test::MemoryCap cap(256ull << 20);
      error = CatchInputError([&] { ReadPly(file); });
    }
    EXPECT_EQ(error.field(), "vertex") << error.what();
    EXPECT_NE(std::string(error.what()).find("file ends after 2 of 2000000000 vertices"),
              std::string::npos)
        << error.what();
  }
}

TEST(Ply, WriteRefusesMismatchedColours) {
  TestFolder folder;
  PointCloud cloud = SampleCloud(true);
  cloud.colors.pop_back();
  EXPECT_THROW(WritePly(folder / "x.ply", cloud), InputError);
  EXPECT_FALSE(std::filesystem::exists(folder / "x.ply"));
}

}  // namespace
}  // namespace viewseq
