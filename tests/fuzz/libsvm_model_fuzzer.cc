// libsvm model text as a package holds it (objects.svm, location models).
#include "engine/package/route_package.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return viewseq::fuzz::Guard(
      [&] { viewseq::InspectLibsvmModel(viewseq::fuzz::Bytes(data, size), "model.svm"); });
}
