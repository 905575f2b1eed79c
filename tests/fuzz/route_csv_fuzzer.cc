// Route CSV (docs/formats.md, "Studio route fields and route CSV"): the studio's route import.
// What was read is then exported as CSV and as JSON and imported again, as a user moving routes
// between files would: both must read back as the same routes (a writer must not write a file
// its reader refuses or reads differently). Then the locations are placed, as the map does.
#include <cstdio>
#include <cstdlib>

#include "engine/route/placement.h"
#include "engine/route/route_files.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

void Same(const std::vector<viewseq::StoredRoute>& a, const std::vector<viewseq::StoredRoute>& b,
          bool names, const char* what) {
  bool same = a.size() == b.size();
  for (std::size_t i = 0; same && i < a.size(); ++i) {
    same = a[i].route.vertices == b[i].route.vertices &&
           (!names || a[i].route.name == b[i].route.name);
  }
  if (!same) {
    std::fprintf(stderr, "finding: routes read from a CSV read back differently from %s\n", what);
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = viewseq::fuzz;
  const auto path = fuzz::WriteInput(fuzz::Bytes(data, size), "routes.csv");
  return fuzz::Guard([&] {
    const std::vector<viewseq::StoredRoute> routes = viewseq::ReadStoredRoutesCsv(path);
    const auto csv = fuzz::Scratch() / "again.csv", json = fuzz::Scratch() / "again.json";
    Same(routes,
         fuzz::MustNotFail(
             [&] {
               viewseq::WriteStoredRoutesCsv(csv, routes);
               return viewseq::ReadStoredRoutesCsv(csv);
             },
             "the CSV export and import"),
         true, "its CSV");
    Same(routes,
         fuzz::MustNotFail(
             [&] {
               viewseq::WriteStoredRoutesJson(json, routes);
               return viewseq::ReadStoredRoutesJson(json);
             },
             "the JSON export and import"),
         false, "its JSON");
    for (const viewseq::StoredRoute& r : routes) {
      viewseq::ValidateRoute(r.route);
      if (viewseq::WithoutZeroLengthSegments(r.route).vertices.size() < 2) continue;
      viewseq::PlacementOptions options;
      options.spacing_m = r.spacing_m;
      viewseq::PlaceLocations(r.route, options);
    }
  });
}
