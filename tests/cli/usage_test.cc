// Issue 18, defects 3-5 and 7 on the command line: exact exit codes (1 bad input, 2 bad
// usage), options named as typed, nothing written on a refusal.
#include <gtest/gtest.h>

#include "engine/io/atomic_file.h"
#include "tests/cli/cli_fixture.h"

namespace viewseq::cli_test {
namespace {

using CliUsage = CliFixture;

TEST_F(CliUsage, OptionValuesOutOfRangeAreUsageErrorsNamedAsTyped) {
  // Was exit 1 with "option 'max_frames' must not be negative".
  ExpectExit(2, {"map", dataset().string(), "--out", (root_ / "m").string(), "--frames", "-1"},
             root_, "viewseq map: --frames -1: must not be negative");
  // Was accepted.
  ExpectExit(2,
             {"map", dataset().string(), "--out", (root_ / "m").string(), "--camera-height", "-1"},
             root_, "--camera-height -1: must be positive");
  // Was exit 1 with "'spacing_m'".
  ExpectExit(2,
             {"route", "place", "--route", route_file().string(), "--spacing", "0", "--out",
              (root_ / "l.json").string()},
             root_, "--spacing 0: must be positive");
  // Was "--width and --height must be positive".
  ExpectExit(2, {"simulate", "--out", (root_ / "s").string(), "--width", "100000"}, root_,
             "--width 100000: must be an integer from 1 to 16384");
  // Was "option 'seeds' must be in [1, 50]".
  ExpectExit(2, {"study", "--out", (root_ / "st").string(), "--seeds", "0"}, root_,
             "viewseq study: --seeds 0: must be in [1, 50]");
  // Were "option 'synthesis.line_of_sight_candidates' ..." and "'angle_source_reach'".
  ExpectExit(2,
             {"synth", "--map", map_dir().string(), "--pose", "0 0 1.2 0 0 0 1", "--out",
              (root_ / "v.png").string(), "--line-of-sight", "-1"},
             root_, "viewseq synth: --line-of-sight -1: must not be negative");
  ExpectExit(2,
             {"synth", "--map", map_dir().string(), "--pose", "0 0 1.2 0 0 0 1", "--out",
              (root_ / "v.png").string(), "--angle-reach", "0.5"},
             root_, "viewseq synth: --angle-reach 0.5: must be 0 (off) or at least 1");
  // An unknown option, a missing value.
  ExpectExit(2, {"map", dataset().string(), "--out", (root_ / "m").string(), "--no-such"}, root_,
             "unknown option --no-such");
  ExpectExit(2, {"route", "place", "--route"}, root_, "--route needs a value");
}

TEST_F(CliUsage, AScaleFromThatIsNotTwoFramesAndADistanceIsAUsageError) {
  ExpectExit(2, {"map", dataset().string(), "--out", (root_ / "m").string(), "--scale-from", "0 x"},
             root_, "--scale-from '0 x': expected \"FRAME_A FRAME_B METRES\"");
  ExpectExit(2,
             {"map", dataset().string(), "--out", (root_ / "m").string(), "--scale-from", "0 2 -3"},
             root_, "--scale-from 0 2 -3: the distance must be a positive number of metres");
  ExpectExit(2,
             {"map", dataset().string(), "--out", (root_ / "m").string(), "--scale-from", "0 7 3"},
             root_, "names frame 7, which is not among the frames mapped (0-2)");
}

TEST_F(CliUsage, ACommandGroupNamesItsSubcommands) {
  // Was "unknown command 'route'" though `route place` and `route export` exist.
  ExpectExit(2, {"route"}, root_, "'route' needs a subcommand: route place, route export");
  ExpectExit(2, {"no-such-command"}, root_, "unknown command 'no-such-command'");
}

TEST_F(CliUsage, AHugeSimulationIsRefusedBeforeAnythingIsAllocated) {
  // Was 6 GB and a raw OpenCV message.
  ExpectExit(2,
             {"simulate", "--out", (root_ / "s").string(), "--width", "16384", "--height", "16384"},
             root_, "--width 16384 --height 16384: 268435456 pixels, more than the 33554432");
  ExpectExit(
      2, {"simulate", "--out", (root_ / "s").string(), "--camera", "pinhole:60000x60000:hfov=60"},
      root_, "--camera pinhole:60000x60000:hfov=60: camera pinhole:60000x60000");
  EXPECT_NE(
      Run({"simulate", "--out", (root_ / "s").string(), "--camera", "pinhole:60000x60000:hfov=60"})
          .err.find("more than the 33554432 (8192x4096) an image may have"),
      std::string::npos);
  EXPECT_FALSE(fs::exists(root_ / "s"));
}

TEST_F(CliUsage, AHugeGeneratedViewIsRefusedBeforeItIsComputed) {
  // Was OpenCV's "Failed to allocate 10800000000 bytes" after 35 s and 2 GB (synth).
  const std::string huge = "pinhole:60000x60000:hfov=60";
  ExpectExit(2,
             {"synth", "--map", map_dir().string(), "--pose", "0 0 1.2 0 0 0 1", "--camera", huge,
              "--out", (root_ / "v.png").string()},
             root_, "--camera " + huge + ": camera pinhole:60000x60000");
  ExpectExit(2,
             {"generate", "--map", map_dir().string(), "--route", route_file().string(), "--camera",
              huge, "--out", (root_ / "views").string()},
             root_, "more than the 33554432 (8192x4096) an image may have");
  ExpectExit(2,
             {"render", "--pose", "0 0 1.2 0 0 0 1", "--camera", huge, "--out",
              (root_ / "r.png").string()},
             root_, "--camera " + huge + ": camera pinhole:60000x60000");
  EXPECT_FALSE(fs::exists(root_ / "v.png"));
  EXPECT_FALSE(fs::exists(root_ / "views"));
  EXPECT_FALSE(fs::exists(root_ / "r.png"));
}

TEST_F(CliUsage, NamedOptionValuesAreUsageErrorsNamedAsTyped) {
  // Each was exit 1, as if a file were bad.
  const std::string pose = "0 0 1.2 0 0 0 1";
  const std::string png = (root_ / "r.png").string();
  ExpectExit(2, {"render", "--pose", "0 0 1 0 0 0", "--out", png}, root_,
             "viewseq render: --pose expects seven numbers");
  ExpectExit(2, {"render", "--pose", pose, "--camera", "foo", "--out", png}, root_,
             "viewseq render: --camera foo: model must be 'pinhole' or 'equirect'");
  ExpectExit(2, {"render", "--pose", pose, "--condition", "rainy", "--out", png}, root_,
             "viewseq render: --condition rainy: unknown condition 'rainy'");
  ExpectExit(2, {"render", "--pose", pose, "--world", "nowhere", "--out", png}, root_,
             "viewseq render: --world nowhere: unknown world 'nowhere'");
  // A scene file that is not there is bad input, as any missing file.
  ExpectExit(1, {"render", "--pose", pose, "--world", (root_ / "w.json").string(), "--out", png},
             root_, "scene file does not exist");
  ExpectExit(2, {"simulate", "--route", "nosuch", "--out", (root_ / "s").string()}, root_,
             "viewseq simulate: --route nosuch: unknown route 'nosuch'");
  ExpectExit(2, {"route", "export", "--name", "nosuch", "--out", (root_ / "r.json").string()},
             root_, "--name nosuch: unknown route 'nosuch'");
  // Was accepted, and wrote a route with its camera under the ground.
  ExpectExit(2, {"route", "export", "--camera-height", "-1", "--out", (root_ / "r.json").string()},
             root_, "--camera-height -1: must be in (0, 10] m");
  ExpectExit(2, {"demo", "--method", "foo", "--out", (root_ / "d").string()}, root_,
             "viewseq demo: --method foo: unknown synthesis method");
  ExpectExit(2, {"demo", "--likelihood", "foo", "--out", (root_ / "d").string()}, root_,
             "viewseq demo: --likelihood foo: unknown likelihood");
  ExpectExit(2, {"demo", "--encoding", "foo", "--out", (root_ / "d").string()}, root_,
             "viewseq demo: --encoding foo: unknown location encoding");
  ExpectExit(2,
             {"import", "images", (dataset() / "images").string(), "--camera", "foo", "--out",
              (root_ / "imported").string()},
             root_, "viewseq import: --camera foo: model must be");
  for (const char* written : {"r.png", "s", "r.json", "d", "imported"}) {
    EXPECT_FALSE(fs::exists(root_ / written)) << written;
  }
}

TEST_F(CliUsage, ARouteThatWouldGetMillionsOfLocationsIsRefused) {
  const fs::path long_route = root_ / "long.json";
  WriteFileAtomically(long_route,
                      std::string(R"({"name": "far", "vertices": [[0, 0], [1e7, 0]]})"));
  ExpectRefused(
      {"route", "place", "--route", long_route.string(), "--out", (root_ / "l.json").string()},
      root_, "route 'far' (10000000.0 m) at a spacing of 10 m would get about 1000004 locations");
  ExpectRefused({"route", "place", "--route", route_file().string(), "--spacing", "1e-9", "--out",
                 (root_ / "l.json").string()},
                root_, "more than 10000; use a larger spacing");
}

TEST_F(CliUsage, ARouteNumberTooLargeNamesTheFile) {
  // Was nlohmann's raw "json.exception.out_of_range.406".
  const fs::path bad = root_ / "bad.json";
  WriteFileAtomically(bad, std::string("{\"name\": \"r\",\n \"vertices\": [[0, 0], [1e400, 0]]}"));
  ExpectRefused({"route", "place", "--route", bad.string(), "--out", (root_ / "l.json").string()},
                root_, bad.string() + ":2: not valid JSON: number overflow parsing '1e400'");
}

TEST_F(CliUsage, AnUnknownImageExtensionIsRefusedBeforeTheViewIsComputed) {
  // Was OpenCV's "could not find encoder" after the whole view was computed.
  ExpectExit(
      2,
      {"synth", "--map", map_dir().string(), "--pose", "0 0 1.2 0 0 0 1", "--camera",
       "pinhole:32x24:hfov=60", "--out", (root_ / "x.jpgx").string()},
      root_,
      "--out " + (root_ / "x.jpgx").string() + ": no image format has the extension '.jpgx'");
}

TEST_F(CliUsage, AFolderThatIsNotADatasetIsBadInput) {
  // Exit 1 (bad input), not 2 (bad usage).
  ExpectRefused({"info", root_.string()}, root_, "is neither a dataset");
}

}  // namespace
}  // namespace viewseq::cli_test
