#pragma once

#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/mapping/map.h"

namespace viewseq {

// Writes `map` as the folder `dir` (docs/formats.md, "Map folder"): points.ply (binary),
// trajectory.tum, map.json and report.json (from map.report). The folder is assembled
// beside `dir` and renamed into place, so it appears only when complete; an existing folder
// is replaced only then. Throws IoError when writing fails, ComputationError when a pose or
// point is not finite.
void SaveMap(const Map& map, const std::filesystem::path& dir);

// Reads a map folder written by SaveMap; the result equals the saved map (image paths are
// resolved against the dataset root recorded in map.json). Throws InputError naming the file
// and field that is missing or malformed.
Map LoadMap(const std::filesystem::path& dir);

// A stable id for a map: 16 hex digits of FNV-1a over the provenance's JSON text.
std::string ProvenanceId(const nlohmann::json& provenance);

}  // namespace viewseq
