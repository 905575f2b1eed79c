// `viewseq localize --package X.vsroute --images DIR [--odometry odometry.csv]
// [--truth truth.csv] [--out result.csv]`: the navigation phase against a route package.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli/command.h"
#include "engine/core/error.h"
#include "engine/io/output_guard.h"
#include "engine/package/navigation_run.h"
#include "engine/package/package_signature.h"
#include "engine/package/route_navigator.h"
#include "engine/package/route_package.h"

namespace viewseq::cli {
namespace {

int RunLocalize(const Args& args) {
  const std::filesystem::path package_path = args.Require("package");
  const std::filesystem::path images = args.Require("images");
  NavigationInputOptions input_options;
  input_options.truth_radius_m = args.GetDouble("truth-radius", input_options.truth_radius_m);
  if (auto out = args.Get("out")) {
    RefuseOutputOverInputs({*out, "--out"}, {{package_path, "--package"},
                                             {images, "--images"},
                                             {args.GetOr("odometry", ""), "--odometry"},
                                             {args.GetOr("truth", ""), "--truth"}});
  }
  LocalizeOptions options;
  options.cut_along_route = !args.Has("no-route-cut");

  std::vector<std::string> trusted;
  if (auto keys = args.Get("trusted")) trusted = ReadTrustedKeys(*keys);
  const RoutePackageContents package = ReadRoutePackage(package_path);
  if (!trusted.empty()) VerifyRoutePackageSignature(package, trusted, package_path.string());
  const std::vector<NavigationInput> inputs = ListNavigationInputs(
      images, package.manifest, args.GetOr("odometry", ""), args.GetOr("truth", ""), input_options);
  if (auto out = args.Get("out")) {
    std::vector<NamedPath> image_inputs;
    for (const NavigationInput& input : inputs) {
      image_inputs.push_back({input.image_path, "image " + input.name});
    }
    RefuseOutputOverInputs({*out, "--out"}, image_inputs);
  }
  RouteNavigator navigator(package);
  const Progress progress = MakeTerminalProgress();
  const LocalizeResult result = LocalizeSequence(navigator, inputs, options, progress);
  FinishTerminalProgress();
  if (auto out = args.Get("out")) WriteLocalizeCsv(*out, result, package.manifest);
  std::cout << DescribeLocalizeResult(result, package.manifest);
  if (auto out = args.Get("out")) std::cout << "per-frame result: " << *out << "\n";
  return 0;
}

const CommandRegistrar kLocalize({
    "localize",
    "navigation phase: localise an image sequence against a route package",
    "",
    {{"package", "X.vsroute", "the route package", ""},
     {"images", "DIR",
      "images in name order, a folder per location (truth from the name), or a dataset folder", ""},
     {"odometry", "CSV", "odometry.csv with one row per image (heading for equirect cuts)", ""},
     {"truth", "CSV", "frame,location rows: the true location of frames (scores the rates)", ""},
     {"truth-radius", "M", "dataset ground truth: distance to count a frame at a location", "1.5"},
     {"no-route-cut", "", "cut equirectangular inputs at the image centre, ignoring odometry", ""},
     {"out", "result.csv", "per-frame most likely location, its belief, the belief vector", ""},
     {"trusted", "KEYS", "refuse the package unless signed by one of these public keys", ""}},
    RunLocalize,
});

}  // namespace
}  // namespace viewseq::cli
