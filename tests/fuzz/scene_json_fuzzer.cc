// Scene JSON (docs/formats.md, Scene JSON).
#include "engine/world/scene.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = viewseq::fuzz::WriteInput(viewseq::fuzz::Bytes(data, size), "scene.json");
  return viewseq::fuzz::Guard([&] { viewseq::LoadSceneJson(path); });
}
