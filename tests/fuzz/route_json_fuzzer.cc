// Route JSON (docs/formats.md, Route JSON), then placing its locations.
#include "engine/route/placement.h"
#include "engine/route/route.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = viewseq::fuzz::WriteInput(viewseq::fuzz::Bytes(data, size), "route.json");
  return viewseq::fuzz::Guard([&] {
    const viewseq::Route route = viewseq::ReadRoute(path);
    viewseq::ValidateRoute(route);
    viewseq::PlaceLocations(route, viewseq::PlacementOptions());
  });
}
