#include "engine/io/output_guard.h"

#include <system_error>

#include <nlohmann/json.hpp>

#include "engine/core/error.h"
#include "engine/io/atomic_file.h"

namespace viewseq {
namespace fs = std::filesystem;
namespace {

// The absolute path with symbolic links resolved as far as the path exists.
fs::path Resolved(const fs::path& path) {
  std::error_code error;
  fs::path absolute = fs::absolute(path, error);
  if (error) absolute = path;
  fs::path resolved = fs::weakly_canonical(absolute, error);
  if (error) resolved = absolute.lexically_normal();
  // "dir/" and "dir" are one folder.
  if (!resolved.has_filename() && resolved.has_parent_path()) resolved = resolved.parent_path();
  return resolved;
}

// True when `inner` is `outer` or lies below it, component by component.
bool IsWithin(const fs::path& inner, const fs::path& outer) {
  auto i = inner.begin();
  for (auto o = outer.begin(); o != outer.end(); ++o, ++i) {
    if (i == inner.end() || *i != *o) return false;
  }
  return true;
}

bool SameFile(const fs::path& a, const fs::path& b) {
  std::error_code error;
  return fs::exists(a, error) && fs::exists(b, error) && fs::equivalent(a, b, error) && !error;
}

std::string Quoted(const fs::path& path) { return "'" + path.string() + "'"; }

const char* MarkerFile(OutputFolderKind kind) {
  switch (kind) {
    case OutputFolderKind::kMap:
      return "map.json";
    case OutputFolderKind::kDataset:
      return "dataset.json";
    case OutputFolderKind::kViews:
      return "locations.json";
    case OutputFolderKind::kStudy:
    case OutputFolderKind::kDemo:
      return "report.json";
  }
  return "";
}

// The "format" of a report.json, or "" when it is not a JSON object with one.
std::string ReportFormat(const fs::path& report) {
  try {
    const nlohmann::json j = nlohmann::json::parse(ReadFileToString(report));
    if (j.is_object()) return j.value("format", "");
  } catch (const std::exception&) {
  }
  return "";
}

// True when `folder` is a folder of `kind`, told by its marker file.
bool IsFolderOfKind(const fs::path& folder, OutputFolderKind kind) {
  std::error_code error;
  if (!fs::is_regular_file(folder / MarkerFile(kind), error)) return false;
  if (kind == OutputFolderKind::kStudy) {
    return ReportFormat(folder / "report.json") == "viewseq-study-report";
  }
  if (kind == OutputFolderKind::kDemo) {
    return ReportFormat(folder / "report.json") == "viewseq-experiment-report";
  }
  return true;
}

// True when `path` lies in a folder of one of this program's kinds that is `input` or lies
// below it.
bool InOutputFolderWithin(const fs::path& path, const fs::path& input) {
  for (fs::path folder = path.parent_path(); IsWithin(folder, input);
       folder = folder.parent_path()) {
    for (OutputFolderKind kind :
         {OutputFolderKind::kMap, OutputFolderKind::kDataset, OutputFolderKind::kViews,
          OutputFolderKind::kStudy, OutputFolderKind::kDemo}) {
      if (IsFolderOfKind(folder, kind)) return true;
    }
    if (folder == input) break;
  }
  return false;
}

}  // namespace

void RefuseOutputOverInputs(const NamedPath& output, const std::vector<NamedPath>& inputs) {
  if (output.path.empty()) return;
  const fs::path out = Resolved(output.path);
  for (const NamedPath& input : inputs) {
    if (input.path.empty()) continue;
    const fs::path in = Resolved(input.path);
    if (in == out || SameFile(in, out)) {
      throw InputError(output.path.string(), 0, "",
                       output.name + " is the input " + input.name + " (" + Quoted(input.path) +
                           "); writing it would destroy the input, choose another output");
    }
    if (IsWithin(in, out)) {
      throw InputError(output.path.string(), 0, "",
                       output.name + " contains the input " + input.name + " (" +
                           Quoted(input.path) +
                           "); replacing it would delete the input, choose another output");
    }
  }
  // Then a file of an input folder (after the loop above, which names the input more exactly
  // when the file is also given as an input of its own).
  std::error_code error;
  if (!fs::is_regular_file(out, error)) return;
  for (const NamedPath& input : inputs) {
    if (input.path.empty()) continue;
    const fs::path in = Resolved(input.path);
    if (IsWithin(out, in) && InOutputFolderWithin(out, in)) {
      throw InputError(output.path.string(), 0, "",
                       output.name + " is a file of the input " + input.name + " (" +
                           Quoted(input.path) +
                           "); writing it would destroy the input, choose another output");
    }
  }
}

void RefuseSameOutputs(const std::vector<NamedPath>& outputs) {
  for (std::size_t i = 0; i < outputs.size(); ++i) {
    if (outputs[i].path.empty()) continue;
    for (std::size_t j = i + 1; j < outputs.size(); ++j) {
      if (outputs[j].path.empty()) continue;
      if (Resolved(outputs[i].path) == Resolved(outputs[j].path)) {
        throw InputError(outputs[j].path.string(), 0, "",
                         outputs[j].name + " is also the output " + outputs[i].name +
                             "; give each output its own path");
      }
    }
  }
}

const char* OutputFolderKindName(OutputFolderKind kind) {
  switch (kind) {
    case OutputFolderKind::kMap:
      return "map folder";
    case OutputFolderKind::kDataset:
      return "dataset folder";
    case OutputFolderKind::kViews:
      return "views folder";
    case OutputFolderKind::kStudy:
      return "study folder";
    case OutputFolderKind::kDemo:
      return "demo folder";
  }
  return "folder";
}

void RefuseReplacingForeignFolder(const NamedPath& folder, OutputFolderKind kind, bool force) {
  if (force || folder.path.empty()) return;
  std::error_code error;
  const fs::file_status status = fs::symlink_status(folder.path, error);
  if (!fs::exists(status)) return;
  const std::string hint = "; choose another path or pass --force to replace it";
  if (!fs::is_directory(status)) {
    throw InputError(folder.path.string(), 0, "",
                     folder.name + " exists and is not a folder (would be replaced by a " +
                         OutputFolderKindName(kind) + ")" + hint);
  }
  if (fs::is_empty(folder.path, error) && !error) return;
  const char* marker = MarkerFile(kind);
  if (IsFolderOfKind(folder.path, kind)) return;
  throw InputError(folder.path.string(), 0, "",
                   folder.name + " exists and is not a " + OutputFolderKindName(kind) + " (no " +
                       marker + "); replacing it would delete its files" + hint);
}

}  // namespace viewseq
