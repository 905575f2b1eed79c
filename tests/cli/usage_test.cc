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
      1, {"simulate", "--out", (root_ / "s").string(), "--camera", "pinhole:60000x60000:hfov=60"},
      root_, "more than the 33554432 (8192x4096) an image may have");
  EXPECT_FALSE(fs::exists(root_ / "s"));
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
