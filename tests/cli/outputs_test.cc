// Defect 1 of issue 18: an output that is an input, or a folder of user files, is refused
// with exit code 1 before any work, and nothing is written or destroyed.
#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "engine/io/dataset_io.h"
#include "engine/io/project_file.h"
#include "engine/package/route_package.h"
#include "tests/cli/cli_fixture.h"
#include "tests/engine/package/package_fixture.h"

namespace viewseq::cli_test {
namespace {

using CliOutputs = CliFixture;

TEST_F(CliOutputs, MapOntoItsDatasetIsRefused) {
  ExpectRefused({"map", dataset().string(), "--out", dataset().string()}, dataset(),
                "--out is the input DATASET");
  // A folder that contains the dataset would delete it too.
  ExpectRefused({"map", dataset().string(), "--out", root_.string()}, dataset(),
                "--out contains the input DATASET");
}

TEST_F(CliOutputs, MapOntoAFolderOfUserFilesNeedsForce) {
  const fs::path user = root_ / "notes";
  WriteFileAtomically(user / "thesis.txt", std::string("months of work"));
  ExpectRefused({"map", dataset().string(), "--out", user.string()}, user,
                "--out exists and is not a map folder");
  // A file in the way is not replaced by a folder either.
  ExpectRefused({"map", dataset().string(), "--out", (user / "thesis.txt").string()}, user,
                "--out exists and is not a folder");
}

TEST_F(CliOutputs, GenerateOntoItsMapOrTheMapsDatasetIsRefused) {
  const std::vector<std::string> common = {
      "generate", "--map", map_dir().string(), "--route", route_file().string(), "--out"};
  auto with_out = [&](const fs::path& out) {
    std::vector<std::string> args = common;
    args.push_back(out.string());
    return args;
  };
  ExpectRefused(with_out(map_dir()), map_dir(), "--out is the input --map");
  ExpectRefused(with_out(dataset()), dataset(), "--out is the input the map's dataset");
  ExpectRefused(with_out(route_file()), route_file(), "--out is the input --route");
  const fs::path user = root_ / "photos";
  WriteFileAtomically(user / "a.jpg", std::string("jpeg"));
  ExpectRefused(with_out(user), user, "--out exists and is not a views folder");
}

TEST_F(CliOutputs, RoutePlaceOntoItsRouteIsRefused) {
  ExpectRefused(
      {"route", "place", "--route", route_file().string(), "--out", route_file().string()},
      route_file(), "--out is the input --route");
  // Another path to the same file (a hard link) is the same input.
  fs::create_hard_link(route_file(), root_ / "alias.json");
  ExpectRefused({"route", "place", "--route", route_file().string(), "--out",
                 (root_ / "alias.json").string()},
                route_file(), "--out is the input --route");
}

TEST_F(CliOutputs, LocalizeOntoItsPackageIsRefused) {
  const fs::path package = root_ / "test.vsroute";
  WriteFileAtomically(package, std::string("PK a package"));
  ExpectRefused({"localize", "--package", package.string(), "--images",
                 (dataset() / "images").string(), "--out", package.string()},
                package, "--out is the input --package");
  ExpectRefused({"localize", "--package", package.string(), "--images",
                 (dataset() / "images").string(), "--out", (dataset() / "images").string()},
                dataset(), "--out is the input --images");
}

TEST_F(CliOutputs, ExportOntoItsProjectIsRefusedEvenWithForce) {
  Project project;
  project.file = root_ / "p.vsproj";
  project.name = "p";
  project.dataset_dir = dataset();
  project.map_dir = map_dir();
  WriteProject(project);
  ExpectRefused({"export", "--project", project.file.string(), "--route", "test", "--out",
                 project.file.string(), "--force"},
                project.file, "--out is the input --project");
  ExpectRefused({"export", "--project", project.file.string(), "--route", "test", "--out",
                 map_dir().string(), "--force"},
                map_dir(), "--out is the input the project's map");
}

TEST_F(CliOutputs, SynthOntoAKeyframeImageIsRefused) {
  const fs::path keyframe = dataset() / "images" / DatasetImageName(1);
  ExpectRefused({"synth", "--map", map_dir().string(), "--pose", "0 0 1.2 0 0 0 1", "--camera",
                 "pinhole:32x24:hfov=60", "--out", keyframe.string()},
                dataset(), "--out is the input keyframe image 1");
  ExpectRefused({"synth", "--map", map_dir().string(), "--pose", "0 0 1.2 0 0 0 1", "--camera",
                 "pinhole:32x24:hfov=60", "--out", (root_ / "v.png").string(), "--records",
                 (root_ / "v.png").string()},
                dataset(), "--records is also the output --out");
  EXPECT_FALSE(fs::exists(root_ / "v.png"));
}

TEST_F(CliOutputs, EvaluateOverItsViewsIsRefused) {
  fs::create_directories(root_ / "views" / "proposed");
  ExpectRefused(
      {"evaluate", "--route", route_file().string(), "--views", (root_ / "views").string(),
       "--test", (root_ / "test").string(), "--out", root_.string()},
      root_ / "views", "is the input --views");
}

TEST_F(CliOutputs, StudyOntoAFolderOfUserFilesNeedsForce) {
  // `study` replaces its --out as a whole; a demo folder (its report.json is not a study's)
  // or user files are not replaced without --force.
  const fs::path user = root_ / "notes";
  WriteFileAtomically(user / "thesis.txt", std::string("months of work"));
  WriteFileAtomically(user / "report.json", std::string(R"({"format": "viewseq-report"})"));
  ExpectRefused({"study", "--out", user.string(), "--quick"}, user,
                "--out exists and is not a study folder");
}

TEST_F(CliOutputs, SimulateReplacesADatasetButNotUserFilesWithoutForce) {
  const fs::path user = root_ / "notes";
  WriteFileAtomically(user / "thesis.txt", std::string("months of work"));
  const std::vector<std::string> small = {"--width",    "16", "--height",     "8",
                                          "--frames",   "2",  "--no-shadows", "--no-depth",
                                          "--no-labels"};
  std::vector<std::string> args = {"simulate", "--out", user.string()};
  args.insert(args.end(), small.begin(), small.end());
  ExpectRefused(args, user, "--out exists and is not a dataset folder");
  // The previous output of the same kind is replaced without --force.
  args = {"simulate", "--out", dataset().string()};
  args.insert(args.end(), small.begin(), small.end());
  RunResult r = Run(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(ReadDataset(dataset()).frames.size(), 2u);
  // --force replaces the user's folder, as asked.
  args = {"simulate", "--out", user.string(), "--force"};
  args.insert(args.end(), small.begin(), small.end());
  r = Run(args);
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(fs::exists(user / "thesis.txt"));
  EXPECT_TRUE(fs::exists(user / "dataset.json"));
}

TEST_F(CliOutputs, MapExportOntoTheMapsDatasetOrAFileOfTheMapIsRefused) {
  // The map's dataset is not named on the command line, but the map is nothing without it.
  ExpectRefused({"map", "export", map_dir().string(), "--format", "colmap-text", "--out",
                 dataset().string(), "--force"},
                dataset(), "--out is the input the map's dataset");
  ExpectRefused({"map", "export", map_dir().string(), "--format", "ply", "--out",
                 (dataset() / "images" / DatasetImageName(0)).string()},
                dataset(), "--out is a file of the input the map's dataset");
  // A file of the map folder itself is part of the input MAP.
  ExpectRefused({"map", "export", map_dir().string(), "--format", "tum", "--out",
                 (map_dir() / "map.json").string()},
                map_dir(), "--out is a file of the input MAP");
  // A new file inside the map folder is not an input.
  const RunResult r = Run({"map", "export", map_dir().string(), "--format", "tum", "--out",
                           (map_dir() / "keyframes.tum").string()});
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(CliOutputs, LocalizeOntoAnInputImageIsRefused) {
  const fs::path package = root_ / "test.vsroute";
  WriteRoutePackage(test::MakeTestPackageContents(), package);
  const fs::path image = dataset() / "images" / DatasetImageName(2);
  ExpectRefused({"localize", "--package", package.string(), "--images",
                 (dataset() / "images").string(), "--out", image.string()},
                dataset(), "--out is the input image " + DatasetImageName(2));
  // Through the dataset: a file of a dataset folder is part of it.
  ExpectRefused({"localize", "--package", package.string(), "--images", dataset().string(), "--out",
                 (dataset() / "dataset.json").string()},
                dataset(), "--out is a file of the input --images");
}

TEST_F(CliOutputs, EvaluateOntoAFileOfItsMapIsRefused) {
  // report.json of a map folder is the map's; evaluate writes DIR/report.json.
  fs::create_directories(root_ / "views" / "proposed");
  ExpectRefused({"evaluate", "--route", route_file().string(), "--views",
                 (root_ / "views").string(), "--test", (root_ / "test").string(), "--map",
                 map_dir().string(), "--out", map_dir().string()},
                map_dir(), "--out is a file of the input --map");
}

TEST_F(CliOutputs, DemoOntoAFolderOfUserFilesNeedsForce) {
  // The demo replaces DIR/dataset, DIR/map and DIR/views: a user's map there would be lost.
  const fs::path user = root_ / "work";
  WriteFileAtomically(user / "map" / "my_notes.txt", std::string("months of work"));
  ExpectRefused({"demo", "--out", user.string(), "--quick"}, user,
                "--out exists and is not a demo folder");
  // A study's folder is not a demo's either.
  const fs::path study = root_ / "study";
  WriteFileAtomically(study / "report.json", std::string(R"({"format": "viewseq-study-report"})"));
  ExpectRefused({"demo", "--out", study.string(), "--quick"}, study,
                "--out exists and is not a demo folder");
}

}  // namespace
}  // namespace viewseq::cli_test
