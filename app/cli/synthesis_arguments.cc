#include "app/cli/synthesis_arguments.h"

#include "engine/io/dataset_io.h"

namespace viewseq::cli {

std::shared_ptr<KeyframeImages> KeyframeImagesFromArgs(const Args& args, const Map& map) {
  if (auto dataset_dir = args.Get("dataset")) {
    const Dataset dataset = ReadDataset(*dataset_dir);
    return KeyframeImagesForMap(map, &dataset);
  }
  return KeyframeImagesForMap(map, nullptr);
}

void ApplySynthesisRuleArgs(const Args& args, SynthesisOptions* options) {
  SynthesisOptions& o = *options;
  if (args.Has("ground")) o.ground_fallback = true;
  if (args.Has("no-ground-under-planes")) o.ground_under_planes = false;
  if (args.Has("sky-fewest-points")) o.sky_fewest_points = true;
  if (args.Has("no-line-of-sight-fewest")) o.line_of_sight_fewest = false;
  if (args.Has("occluded-ground-nearby")) o.occluded_ground_nearby = true;
  if (args.Has("no-ground-source-nearest")) o.ground_source_nearest = false;
  if (args.Has("no-sky-column")) o.sky_visibility_column = false;
  if (args.Has("no-sky-above-surface")) o.sky_above_surface = false;
  if (args.Has("sweep-empty")) o.sweep_empty_windows = true;
  o.sky_lift_max_deg = args.GetDouble("sky-lift", o.sky_lift_max_deg);
  o.angle_source_reach = args.GetDouble("angle-reach", o.angle_source_reach);
  o.sky_visibility_margin_px =
      static_cast<int>(args.GetInt("sky-margin", o.sky_visibility_margin_px));
  if (args.Has("sky-5deg")) {
    o.sky_from_nearest_panorama = false;
    o.sky_visibility_candidates = 0;
  }
  if (auto source = args.Get("source")) o.source_choice = SourceChoiceFromName(*source);
  o.ground_max_source_distance_m =
      args.GetDouble("ground-distance", o.ground_max_source_distance_m);
  o.neighbour_bracket_reach =
      static_cast<int>(args.GetInt("bracket-reach", o.neighbour_bracket_reach));
  o.neighbour_depth_min = static_cast<int>(args.GetInt("neighbour-depth", o.neighbour_depth_min));
  o.plane_fit_min_points = static_cast<int>(args.GetInt("plane-fit", o.plane_fit_min_points));
  o.line_of_sight_candidates =
      static_cast<int>(args.GetInt("line-of-sight", o.line_of_sight_candidates));
  o.line_of_sight_nearest =
      static_cast<int>(args.GetInt("line-of-sight-nearest", o.line_of_sight_nearest));
  if (args.Has("line-of-sight-view-points")) o.line_of_sight_view_points = true;
  o.second_source_candidates =
      static_cast<int>(args.GetInt("second-sources", o.second_source_candidates));
}

std::vector<OptionSpec> WithSynthesisRuleOptions(std::vector<OptionSpec> own) {
  const std::vector<OptionSpec> rules = {
      {"source", "RULE", "keyframe of a window: nearest (to the patch) or angle", "angle"},
      {"sky-5deg", "",
       "empty windows above the horizon by the 5-degree rule, not the nearest panorama", ""},
      {"sky-fewest-points", "",
       "empty windows above the horizon: when no nearby panorama sees them free of map points, "
       "the one that sees the fewest",
       ""},
      {"sky-margin", "PX",
       "the nearby panoramas' check for map points covers the window widened by PX on every side",
       "0"},
      {"no-sky-column", "",
       "the nearby panoramas' check for map points covers the window only, not its column up to "
       "80 degrees elevation",
       ""},
      {"no-sky-above-surface", "",
       "the nearby panoramas' check does not ask that a panorama sees over the top of the "
       "surface the view sees below an empty window",
       ""},
      {"sweep-empty", "",
       "empty windows above the horizon take the depth at which three nearby keyframes agree "
       "best, when clearly better than at infinity (rule swept_plane)",
       ""},
      {"sky-lift", "DEG",
       "empty windows above the horizon that no nearby panorama sees free: the nearest one's "
       "sky above them, turned up by at most DEG (0: off)",
       "40"},
      {"ground", "", "map windows without points through the ground plane (VO maps)", ""},
      {"ground-distance", "M", "ground patches need a keyframe this close", "10"},
      {"no-ground-under-planes", "",
       "windows with a plane do not stand on the ground plane (no plane_on_ground rule)", ""},
      {"bracket-reach", "N",
       "an empty window between two agreeing planes of its row or column at most N windows "
       "away takes their interpolated depth (0: off)",
       "0"},
      {"neighbour-depth", "N",
       "an empty window with N agreeing planes among its 8 neighbours takes their depth (0: off)",
       "3"},
      {"plane-fit", "N",
       "a window whose front points (N or more) lie on a plane takes that plane, not a "
       "fronto-parallel one (0: off)",
       "6"},
      {"line-of-sight", "N", "keyframes tried for a clear line of sight (0: off)", "64"},
      {"line-of-sight-nearest", "N",
       "no keyframe of the rule with a clear line of sight: the N nearest to the patch are tried "
       "too (0: off)",
       "16"},
      {"line-of-sight-view-points", "",
       "map points the new view itself sees in front of a window's patch count as in a "
       "source's line of sight too",
       ""},
      {"no-line-of-sight-fewest", "",
       "no keyframe with a clear line of sight: the rule's first, not the one with the fewest map "
       "points in the way",
       ""},
      {"occluded-ground-nearby", "",
       "a ground patch no keyframe sees clear: rotation only from the 5-degree keyframe, as "
       "empty windows below the horizon",
       ""},
      {"angle-reach", "X",
       "angle rule: keyframes farther from a patch than X times the view's distance to it rank "
       "after the nearer ones (0: off)",
       "2"},
      {"no-ground-source-nearest", "",
       "a ground patch takes the keyframe closest in direction, not the one nearest to it", ""},
      {"second-sources", "N",
       "pixels a window's source does not see: from the next N keyframes (0: unfilled)", "8"},
  };
  own.insert(own.end(), rules.begin(), rules.end());
  return own;
}

std::vector<NamedPath> SynthesisInputs(const Args& args, const Map& map) {
  std::vector<NamedPath> inputs = {{args.GetOr("map", ""), "--map"},
                                   {map.dataset_root, "the map's dataset"},
                                   {args.GetOr("dataset", ""), "--dataset"}};
  for (const Keyframe& keyframe : map.keyframes) {
    inputs.push_back({keyframe.image_path, "keyframe image " + std::to_string(keyframe.id)});
  }
  return inputs;
}

}  // namespace viewseq::cli
