// Route packages (.vsroute): the zip reader, the manifest and the package validation.
#include "engine/package/route_package.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = viewseq::fuzz::WriteInput(viewseq::fuzz::Bytes(data, size), "p.vsroute");
  return viewseq::fuzz::Guard([&] { viewseq::ReadRoutePackage(path); });
}
