#include "engine/route/route_files.h"

#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <string>

#include <gtest/gtest.h>
#include <unistd.h>

#include "engine/core/error.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

fs::path Scratch(const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("viewseq_route_files_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir / name;
}

fs::path WriteText(const std::string& name, const std::string& text) {
  const fs::path path = Scratch(name);
  std::ofstream(path, std::ios::binary) << text;
  return path;
}

std::string InputErrorOf(const std::function<void()>& read) {
  try {
    read();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

StoredRoute Sample(int id, const std::string& name, std::vector<Eigen::Vector2d> vertices) {
  StoredRoute r;
  r.id = id;
  r.route.name = name;
  r.route.vertices = std::move(vertices);
  return r;
}

TEST(RouteFiles, JsonKeepsTheStudioFields) {
  StoredRoute a = Sample(3, "a", {{0, 0}, {0.1, 1e-7}});
  a.spacing_m = 2.5;
  a.visible = false;
  a.editable = false;
  const fs::path path = Scratch("fields.json");
  WriteStoredRoutesJson(path, {a, Sample(7, "b", {{1, 2}, {3, 4}})});
  const std::vector<StoredRoute> read = ReadStoredRoutesJson(path);
  ASSERT_EQ(read.size(), 2u);
  EXPECT_EQ(read[0].id, 3);
  EXPECT_EQ(read[0].route.name, "a");
  EXPECT_EQ(read[0].route.vertices, a.route.vertices);
  EXPECT_EQ(read[0].spacing_m, 2.5);
  EXPECT_FALSE(read[0].visible);
  EXPECT_FALSE(read[0].editable);
  EXPECT_EQ(read[1].id, 7);
  EXPECT_TRUE(read[1].visible);
}

TEST(RouteFiles, JsonNumbersOutOfRangeNameTheFile) {
  // nlohmann's out_of_range.406 escaped the studio's route import before it moved here.
  const fs::path path =
      WriteText("huge.json", "{\"routes\": [{\"name\": \"r\",\n \"vertices\": [[1e400, 0]]}]}");
  const std::string message = InputErrorOf([&] { ReadStoredRoutesJson(path); });
  EXPECT_NE(message.find("huge.json"), std::string::npos) << message;
}

TEST(RouteFiles, JsonIdsOutsideTheirRangeAreRefused) {
  // An id of INT_MAX overflowed when the next id was counted from it; larger ones wrapped.
  for (const char* id : {"2147483647", "-1", "10000000000000000000"}) {
    const fs::path path = WriteText(
        "ids.json", std::string("[{\"id\": ") + id + ", \"vertices\": [[0, 0], [1, 0]]}]");
    const std::string message = InputErrorOf([&] { ReadStoredRoutesJson(path); });
    EXPECT_NE(message.find("routes[0].id"), std::string::npos) << id << ": " << message;
  }
}

TEST(RouteFiles, CsvRoundTripsEveryFiniteNumberExactly) {
  const double big = std::numeric_limits<double>::max();
  const StoredRoute r = Sample(1, "r", {{big, -big}, {0.1, 1.0 / 3}, {5e-324, -0.0}});
  const fs::path path = Scratch("exact.csv");
  WriteStoredRoutesCsv(path, {r});
  const std::vector<StoredRoute> read = ReadStoredRoutesCsv(path);
  ASSERT_EQ(read.size(), 1u);
  EXPECT_EQ(read[0].route.vertices, r.route.vertices);
}

TEST(RouteFiles, CsvNamesThatWouldBreakARowAreWrittenReadably) {
  // A route named "#1" was written as comment rows: its vertices were lost on import.
  const fs::path path = Scratch("names.csv");
  WriteStoredRoutesCsv(path,
                       {Sample(1, "#1", {{0, 0}, {1, 0}}), Sample(2, "a,b\nc", {{2, 0}, {3, 0}}),
                        Sample(3, "d\re", {{4, 0}, {5, 0}})});
  const std::vector<StoredRoute> read = ReadStoredRoutesCsv(path);
  ASSERT_EQ(read.size(), 3u);
  EXPECT_EQ(read[0].route.name, " #1");
  EXPECT_EQ(read[0].route.vertices.size(), 2u);
  EXPECT_EQ(read[1].route.name, "a b c");
  EXPECT_EQ(read[1].route.vertices.size(), 2u);
  // A carriage return inside a name reads back as it is (fuzz finding
  // tests/fuzz/findings/route_csv/crash-9dc8a9..: the writer once replaced it).
  EXPECT_EQ(read[2].route.name, "d\re");
}

TEST(RouteFiles, CsvErrorsNameFileLineAndField) {
  fs::path path = WriteText("bad.csv", "route,x,y\na,1,2\na,1\n");
  std::string message = InputErrorOf([&] { ReadStoredRoutesCsv(path); });
  EXPECT_NE(message.find("bad.csv"), std::string::npos) << message;
  EXPECT_NE(message.find('3'), std::string::npos) << message;
  path = WriteText("bad.csv", "route,x,y\na,1,1e400\n");
  message = InputErrorOf([&] { ReadStoredRoutesCsv(path); });
  EXPECT_NE(message.find("1e400"), std::string::npos) << message;
  path = WriteText("bad.csv", "route,x,y\n");
  EXPECT_NE(InputErrorOf([&] { ReadStoredRoutesCsv(path); }), "");
  EXPECT_THROW(ReadStoredRoutesCsv(Scratch("missing.csv")), IoError);
  EXPECT_THROW(ReadStoredRoutesJson(Scratch("missing.json")), IoError);
}

}  // namespace
}  // namespace viewseq
