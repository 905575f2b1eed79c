#include "engine/io/project_file.h"

#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "engine/io/json_util.h"
#include "tests/engine/io/test_folder.h"

namespace viewseq {
namespace {

namespace fs = std::filesystem;

Project SampleProject(const fs::path& folder) {
  Project project;
  project.file = folder / "campus.vsproj";
  project.name = "campus loop";
  project.world = "campus";
  project.dataset_dir = folder / "data/dataset";
  project.map_dir = folder / "data/map";
  project.routes.push_back({{"name", "loop"}, {"points", {{0, 0}, {10, 0}}}});
  project.views_dirs["loop"] = folder / "views/loop";
  project.settings = {{"mapping", {{"min_track_length", 5}}}};
  return project;
}

TEST(Project, RoundTripWithRelativePaths) {
  TestFolder folder;
  const Project project = SampleProject(folder.path());
  WriteProject(project);
  const nlohmann::json json = ReadJsonFile(project.file);
  EXPECT_EQ(json["format"], "viewseq-project");
  EXPECT_EQ(json["version"], 1);
  EXPECT_EQ(json["dataset"], "data/dataset");
  EXPECT_EQ(json["views"]["loop"], "views/loop");

  // Moving the whole folder keeps the project valid.
  const fs::path moved = folder / "moved";
  fs::create_directories(moved);
  fs::rename(project.file, moved / "campus.vsproj");
  const Project back = ReadProject(moved / "campus.vsproj");
  EXPECT_EQ(back.file, fs::absolute(moved / "campus.vsproj"));
  EXPECT_EQ(back.name, project.name);
  EXPECT_EQ(back.world, "campus");
  EXPECT_EQ(back.dataset_dir, moved / "data/dataset");
  EXPECT_EQ(back.map_dir, moved / "data/map");
  ASSERT_EQ(back.routes.size(), 1u);
  EXPECT_EQ(back.routes[0], project.routes[0]);
  EXPECT_EQ(back.views_dirs.at("loop"), moved / "views/loop");
  EXPECT_EQ(back.settings, project.settings);
}

TEST(Project, EmptyPathsStayEmpty) {
  TestFolder folder;
  Project project;
  WriteProject(project, folder / "empty.vsproj");
  const Project back = ReadProject(folder / "empty.vsproj");
  EXPECT_TRUE(back.dataset_dir.empty());
  EXPECT_TRUE(back.map_dir.empty());
  EXPECT_TRUE(back.routes.empty());
}

TEST(Project, RefusesWrongFormatVersionAndTypes) {
  TestFolder folder;
  const fs::path file = folder / "p.vsproj";
  auto expect = [&](const std::string& text, const std::string& field, const std::string& words) {
    WriteFileAtomically(file, text);
    const InputError error = CatchInputError([&] { ReadProject(file); });
    EXPECT_EQ(error.file(), fs::absolute(file).string());
    EXPECT_EQ(error.field(), field) << error.what();
    EXPECT_NE(std::string(error.what()).find(words), std::string::npos) << error.what();
  };
  expect(R"({"format":"something-else","version":1})", "format", "not a ViewSeq project");
  expect(R"({"format":"viewseq-project","version":2})", "version",
         "version 2 is not supported; this build reads version 1 (written by a newer ViewSeq)");
  expect(R"({"format":"viewseq-project"})", "version", "is missing");
  expect(R"({"format":"viewseq-project","version":1,"routes":[1]})", "routes[0]",
         "must be a JSON object");
  expect(R"({"format":"viewseq-project","version":1,"views":{"a":3}})", "views.a",
         "must be a string");
  expect(R"({"format":"viewseq-project","version":1,"name":5})", "name", "must be a string");
}

}  // namespace
}  // namespace viewseq
