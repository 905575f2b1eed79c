#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace viewseq {

// A path a command reads or writes, with the name the user gave it ("--map", "DATASET",
// "the map's dataset"), so that a refusal can say which of their arguments is at fault.
struct NamedPath {
  std::filesystem::path path;
  std::string name;
};

// Refuses an output that would destroy an input: throws InputError (naming the output, its
// option and the input) when `output` is the same file or folder as one of `inputs` (also
// through symbolic or hard links) or a folder that contains one of them (replacing it would
// delete the input). A new file or folder inside an input folder is allowed, but not an
// existing file inside an input folder that this program wrote as a whole (a map, dataset,
// views or study folder, known by its marker file): every file of such a folder is part of
// the input (`--out MAP/report.json`). Inputs with an empty path are skipped. Call it before
// any work is done.
void RefuseOutputOverInputs(const NamedPath& output, const std::vector<NamedPath>& inputs);

// Refuses outputs that are the same path as each other (`--out x.png --labels x.png`).
void RefuseSameOutputs(const std::vector<NamedPath>& outputs);

// The kinds of folder a command replaces as a whole, each recognised by the file it always
// writes at its top: a map folder (map.json), a dataset folder (dataset.json), a generated
// views folder (locations.json), a study folder (report.json of format
// "viewseq-study-report"), a demo folder (report.json of format
// "viewseq-experiment-report").
enum class OutputFolderKind { kMap, kDataset, kViews, kStudy, kDemo };
const char* OutputFolderKindName(OutputFolderKind kind);

// Refuses to replace what exists at `folder` unless it is an empty folder or a folder of
// `kind` (a file, or a folder of user files, would be deleted): throws InputError naming the
// folder and its option, telling the user about --force. Does nothing when `force` is set.
void RefuseReplacingForeignFolder(const NamedPath& folder, OutputFolderKind kind, bool force);

}  // namespace viewseq
