// `viewseq package verify X.vsroute`: reads and validates a route package, prints its summary.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "app/cli/command.h"
#include "engine/core/error.h"
#include "engine/package/route_navigator.h"
#include "engine/package/route_package.h"

namespace viewseq::cli {
namespace {

int RunVerify(const Args& args) {
  if (args.positional().size() != 1) throw UsageError("expects one package file");
  const std::filesystem::path path = args.positional()[0];
  try {
    const RoutePackageContents contents = ReadRoutePackage(path);
    // Loading the models checks them the way the navigation phase uses them.
    const RouteNavigator navigator(contents);
    std::cout << DescribeRoutePackage(contents, std::filesystem::file_size(path));
    std::cout << "package OK: " << path.string() << "\n";
    return 0;
  } catch (const Error& e) {
    // A refused package is this command's answer, not a usage error: exit 1.
    std::cerr << "package REFUSED: " << e.what() << "\n";
    return 1;
  }
}

const CommandRegistrar kVerify({
    "package verify",
    "check a route package (format, version, checksums, models) and print its summary",
    "X.vsroute",
    {},
    RunVerify,
});

}  // namespace
}  // namespace viewseq::cli
