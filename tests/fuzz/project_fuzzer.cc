// Project files (.vsproj, docs/formats.md, Project file) and their experiment settings.
#include "engine/io/project_file.h"
#include "engine/pipeline/project_export.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto path = viewseq::fuzz::WriteInput(viewseq::fuzz::Bytes(data, size), "p.vsproj");
  return viewseq::fuzz::Guard([&] {
    const viewseq::Project project = viewseq::ReadProject(path);
    viewseq::ExperimentOptionsFromSettings(project.settings, path.string());
  });
}
