// Routes JSON (docs/formats.md, "Studio route fields and route CSV"): the studio's route import
// and a project's routes ({"routes": [..]}, a bare array or one route object, with id,
// spacing_m, visible, editable). What was read is exported again as JSON and must read back as
// the same routes, and as CSV, which must read back as the same vertices (the CSV keeps no
// ids or spacing, and consecutive routes of the same name become one); then the locations are
// placed with each route's spacing, as the map does.
#include <cstdio>
#include <cstdlib>
#include <vector>

#include <Eigen/Core>

#include "engine/route/placement.h"
#include "engine/route/route_files.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fuzz = viewseq::fuzz;
  const auto path = fuzz::WriteInput(fuzz::Bytes(data, size), "routes.json");
  return fuzz::Guard([&] {
    const std::vector<viewseq::StoredRoute> routes = viewseq::ReadStoredRoutesJson(path);
    const auto json = fuzz::Scratch() / "again.json", csv = fuzz::Scratch() / "again.csv";
    const std::vector<viewseq::StoredRoute> again = fuzz::MustNotFail(
        [&] {
          viewseq::WriteStoredRoutesJson(json, routes);
          return viewseq::ReadStoredRoutesJson(json);
        },
        "the JSON export and import");
    bool same = again.size() == routes.size();
    for (std::size_t i = 0; same && i < routes.size(); ++i) {
      same = again[i].id == routes[i].id && again[i].route.vertices == routes[i].route.vertices &&
             again[i].spacing_m == routes[i].spacing_m && again[i].visible == routes[i].visible;
    }
    if (!same) {
      std::fprintf(stderr, "finding: routes read back differently from their JSON\n");
      std::abort();
    }
    std::vector<Eigen::Vector2d> vertices, csv_vertices;
    for (const viewseq::StoredRoute& r : routes) {
      vertices.insert(vertices.end(), r.route.vertices.begin(), r.route.vertices.end());
    }
    if (!vertices.empty()) {
      const std::vector<viewseq::StoredRoute> from_csv = fuzz::MustNotFail(
          [&] {
            viewseq::WriteStoredRoutesCsv(csv, routes);
            return viewseq::ReadStoredRoutesCsv(csv);
          },
          "the CSV export and import");
      for (const viewseq::StoredRoute& r : from_csv) {
        csv_vertices.insert(csv_vertices.end(), r.route.vertices.begin(), r.route.vertices.end());
      }
      if (csv_vertices != vertices) {
        std::fprintf(stderr, "finding: routes read back with other vertices from their CSV\n");
        std::abort();
      }
    }
    for (const viewseq::StoredRoute& r : routes) {
      viewseq::ValidateRoute(r.route);
      if (viewseq::WithoutZeroLengthSegments(r.route).vertices.size() < 2) continue;
      viewseq::PlacementOptions options;
      options.spacing_m = r.spacing_m;
      viewseq::PlaceLocations(r.route, options);
    }
  });
}
