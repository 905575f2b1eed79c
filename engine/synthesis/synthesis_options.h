#pragma once

#include <limits>
#include <string>

#include <nlohmann/json.hpp>

#include "engine/geometry/camera.h"

namespace viewseq {

// Which keyframe a window with a plane patch is mapped from, among those that see it.
enum class SourceChoice {
  kNearest,  // the keyframe nearest to the patch (the paper)
  kAngle,    // the keyframe whose ray to the patch is closest in direction to the new view's
};

// How the depth of a window's virtual plane comes from the map points in the window.
enum class WindowDepth {
  kMean,          // the mean depth of the points (the paper)
  kFrontSurface,  // the median depth of the nearest group of points (see SynthesisOptions)
};

// Options of the window-wise homography synthesis (the paper's Sec. IV-B).
struct SynthesisOptions {
  // The new view: a pinhole camera without distortion (default 640x480, 70 degrees
  // horizontal field of view).
  Camera camera = Camera::PinholeFromHfov(640, 480, 70.0);
  // Plane depth of windows with points. kFrontSurface sorts the window's point depths, splits
  // them into groups where one depth exceeds the previous by more than front_surface_gap
  // (a ratio), and takes the median of the nearest group that holds at least a quarter of
  // the points: a window that shows a crown in front of a facade shows the crown, which
  // hides the facade behind it, while the mean puts the plane in the air between them.
  WindowDepth window_depth = WindowDepth::kFrontSurface;
  double front_surface_gap = 1.25;
  // Line of sight for windows with a plane: among the first line_of_sight_candidates (64)
  // keyframes by the source rule that see the whole patch, the first one whose pyramid
  // from its centre through the patch (from 0.5 m up to line_of_sight_fraction of the way)
  // holds no map point: a keyframe that sees another object in front of the patch (from the
  // acquisition road: the tree rows beside it) pastes that object. 0 turns the check off;
  // when no candidate is clear the rule's choice stands.
  int line_of_sight_candidates = 64;
  double line_of_sight_fraction = 0.85;
  // With line_of_sight_candidates: when no candidate is clear, the candidate whose pyramid
  // holds the fewest map points (counted up to 64) instead of the rule's first choice: the
  // least occluded of the keyframes that see the patch (docs/modules/synthesis.md, "The
  // fourth round": +4.6 points of highest-score rate over five seeds of the study).
  bool line_of_sight_fewest = true;
  // With line_of_sight_candidates: when no candidate of the rule is clear, the
  // line_of_sight_nearest keyframes nearest to the patch (that see all of it) are tried as
  // well, the first clear one (or one with fewer points in the way) taken: from far along the
  // view's ray every keyframe may look through the same tree row, while one beside the patch
  // sees it free (docs/modules/synthesis.md, "The sixth round"). 0 turns it off.
  int line_of_sight_nearest = 16;
  // With line_of_sight_candidates: map points inside the new view's own pyramid to the patch
  // count as in a source's way too. Off: those are what the view itself sees in front of the
  // patch (the nearer points of its window), so a keyframe beside the viewpoint is not
  // blocked by them (docs/modules/synthesis.md, "The eighth round": +7.0 points of the
  // study's highest-score rate on the acquisition road, +1.4 on the mean).
  bool line_of_sight_view_points = false;
  // With line_of_sight_candidates: a window whose patch lies on the ground (its front points,
  // or the ground of a plane standing on it at the window's centre) and that no candidate
  // sees clear is filled as the empty windows below the horizon are, rotation only from the
  // keyframe of the 5-degree rule (rule ground_nearby): from the acquisition road hedges and
  // crowns stand in front of the square's paving, and the ground near the keyframe is more
  // like it than the hedge.
  bool occluded_ground_nearby = false;
  // A window whose patch lies on the ground (as for occluded_ground_nearby) takes its source
  // by distance to the patch, not by the angle rule: the angle rule prefers a keyframe far
  // behind the viewpoint on nearly the same ray, which sees the ground at a grazing angle
  // (on the campus 45 m away at 1.5 degrees, where one 15 m to the side sees it at 4.6;
  // docs/modules/synthesis.md, "The fifth round": +8.7 points of Table I's highest-score rate
  // over seeds 1-5).
  bool ground_source_nearest = true;
  // With the angle rule: a keyframe farther from the patch than angle_source_reach times the
  // view's own distance to it ranks after every keyframe within that reach (those beyond by
  // distance), so that a keyframe far behind the view on nearly the same ray, which sees the
  // patch small and behind everything between, is not taken while a nearer one sees it.
  // 0 turns it off (docs/modules/synthesis.md, "The fifth round": 2 gives Table I 78.3
  // against 62.7 over seeds 1-5).
  double angle_source_reach = 2;
  // A window whose front points (kFrontSurface's group, or all points) number at least
  // plane_fit_min_points and lie on a plane (residuals within 5 % of their depth, spread over
  // more than a line, not seen at a grazing angle) takes that plane instead of a
  // fronto-parallel one: the ground and oblique facades map exactly. 0 turns it off. Six: on
  // real photographs (Strecha, dense flow points) mean SSIM 0.684 -> 0.723, Table I unchanged
  // within its noise (docs/modules/synthesis.md, "The tenth round").
  int plane_fit_min_points = 6;
  // A window without points whose neighbours (8-neighbourhood) hold at least
  // neighbour_depth_min planes whose depths agree within front_surface_gap takes a
  // fronto-parallel plane at their median depth (rule neighbour_depth): the sparse map
  // leaves holes inside surfaces it saw. 0 turns it off. Three: the distance study +1.0 ± 0.8
  // paired over seeds 1-5, Table I's fast path +0.7 (docs/modules/synthesis.md, "The
  // thirteenth round").
  int neighbour_depth_min = 3;
  // An empty window between two windows with planes in its row (or else its column), each at
  // most this many windows away, whose depths agree within front_surface_gap, takes the depth
  // interpolated between them (rule neighbour_depth). 0 turns it off.
  int neighbour_bracket_reach = 0;
  // Window edge in pixels; windows tile the image from the top-left corner (the last row and
  // column may be narrower).
  int window_px = 32;
  // Depth range along the new view's optical axis of the points that count for a window.
  double near_m = 0.5;
  double far_m = 200.0;
  // A window needs at least this many points for a plane; fewer is treated as empty (sky).
  int min_points_per_window = 1;
  // Maximum angle between the new view's viewing direction and that of the keyframe used for
  // windows without points (the paper's 5 degrees).
  double sky_max_angle_deg = 5.0;
  // Bucket edge of the point index in metres; 0 takes the map's `bucket_size_m`.
  double bucket_size_m = 0.0;
  // Step in pixels of the exact source-coordinate grid inside a window for keyframes whose
  // sampling is not a plain homography (equirectangular or distorted); source coordinates
  // between grid nodes are interpolated bilinearly. 1 computes every pixel exactly.
  int mapping_grid_px = 8;
  // Colour of unfilled pixels (BGR).
  int unfilled_gray = 0;
  SourceChoice source_choice = SourceChoice::kAngle;
  // Windows without points above the horizon (world z up) are copied, rotation only, from
  // the equirectangular keyframe nearest to the viewpoint (a panorama sees every direction)
  // instead of the nearest keyframe whose own axis is within sky_max_angle_deg.
  bool sky_from_nearest_panorama = true;
  // With sky_from_nearest_panorama: the panorama must also see that direction free of map
  // points. Among the sky_visibility_candidates panoramas nearest to the viewpoint, the
  // nearest one whose pyramid through the window's corner directions (from its own centre,
  // near_m to far_m) holds no map point is used; if none does, the nearest. A window without
  // points tells that the map sees nothing in that direction from the new viewpoint; a
  // panorama that sees points there shows an object (a wall, a crown beside the road) the new
  // view does not have. 0 turns the check off.
  int sky_visibility_candidates = 256;
  // With sky_visibility_candidates: when no candidate sees the directions free, the one that
  // sees the fewest points there (counted up to 256) instead of the nearest.
  bool sky_fewest_points = false;
  // The directions checked for map points: the window widened by this many pixels on every
  // side (a sparse map has few points on a far facade, so a window-sized cone misses them).
  int sky_visibility_margin_px = 0;
  // With sky_visibility_candidates: the directions checked are the window's column from the
  // window up to 80 degrees above the horizon, not the window alone. A sparse map has few
  // points on a facade but many on its roof line: a panorama that sees map points above the
  // window's directions sees an object there that rises higher (docs/modules/synthesis.md,
  // "The third round": +3.1 points of highest-score rate over five seeds of the study).
  bool sky_visibility_column = true;
  // With sky_visibility_candidates: when no candidate sees the directions free, the nearest
  // panorama's directions are turned upwards (5-degree steps, at most this many degrees)
  // until its window frustum holds no map point (rule sky_lifted): the new view sees nothing
  // there, the panoramas on the road see what rises beside it. 0 turns it off. 40 degrees:
  // five seeds of the study, docs/modules/synthesis.md "The fourth round".
  double sky_lift_max_deg = 40;
  // With sky_visibility_candidates: a panorama counts as seeing an empty window's directions
  // free only if its ray along the window's lowest direction passes above the top edge of
  // the nearest surface the new view sees below the window in its column (the plane of the
  // first window with one): a panorama close to a facade sees the facade where the new view,
  // farther away, sees the sky above it, even where the map has no point on the facade's
  // upper part.
  bool sky_above_surface = true;
  // An empty window above the horizon takes the depth at which the nearest panorama and two
  // keyframes sweep_baseline_m before and after it agree best, when they agree clearly
  // better than at infinity (rule swept_plane; engine/synthesis/plane_sweep.h): the facades
  // across an open square have no map points (too little parallax from the road), and the
  // sky rule pastes them as if at infinity, too low in a view nearer to them.
  bool sweep_empty_windows = false;
  double sweep_baseline_m = 4.0;
  // Windows without points whose four corner rays all meet the ground plane within far_m are
  // mapped through that plane (the nearest keyframe that sees the patch) instead of by the
  // rotation-only rule, which would paste the ground seen from a distant keyframe. The plane
  // is z = ground_height_m in the map; NaN takes it from the map: the median keyframe height
  // minus the camera height recorded by visual odometry (map provenance), and no ground
  // plane for maps without one (posed images).
  bool ground_fallback = false;
  double ground_height_m = std::numeric_limits<double>::quiet_NaN();
  // The ground patch is used only when a keyframe within this distance of it sees it whole:
  // farther keyframes see it at a grazing angle, often behind hedges and kerbs.
  double ground_max_source_distance_m = 10.0;
  // Windows with a plane stand on the ground: each pixel takes the nearer of the window's
  // plane and the ground plane (rule plane_on_ground), so the paving in front of a trunk or a
  // wall is mapped as ground, not pasted at the depth of what stands behind it. Needs the
  // ground plane (ground_height_m or the map's); off without one.
  bool ground_under_planes = true;
  // Pixels of a window its source does not see (a pinhole source's field of view ends inside
  // the patch) are taken from the other keyframes in the order of the source rule, trying at
  // most this many (engine/synthesis/second_source.h). 0 leaves them unfilled.
  int second_source_candidates = 8;

  // Throws OptionsError naming the field.
  void Check() const;
};

// Named settings of the synthesis (`--method`). kPaper is the paper's method: fronto-parallel
// planes at the mean point depth, the keyframe nearest to the patch, the 5-degree sky rule
// for windows without points. kOurs is the best measured (docs/modules/synthesis.md): the
// nearest surface of a window's points, the keyframe closest in direction with a clear line
// of sight, and sky from a nearby panorama that sees the window's column free of map
// points. The defaults of SynthesisOptions are kOurs.
enum class SynthesisMethod { kPaper, kOurs };
const char* SynthesisMethodName(SynthesisMethod method);  // "paper", "ours"
// Throws InputError naming the method for another name.
SynthesisMethod SynthesisMethodFromName(const std::string& name);
// Sets the fields the method decides (source rule, plane depth, line of sight, sky rules,
// ground); leaves the camera, window, depth range, grids and colours.
void ApplySynthesisMethod(SynthesisMethod method, SynthesisOptions* options);

// "nearest" or "angle"; throws InputError for another name.
SourceChoice SourceChoiceFromName(const std::string& name);
// The method-deciding fields and the window grid, for reports (not read back).
nlohmann::json SynthesisOptionsToJson(const SynthesisOptions& options);

// Options of the scaling baseline.
struct ScalingOptions {
  Camera camera = Camera::PinholeFromHfov(640, 480, 70.0);
  // Nominal scene depth in metres: moving forward by d along the view direction scales the
  // source view about its centre by nominal_depth_m / (nominal_depth_m - d).
  double nominal_depth_m = 20.0;
  // The scale factor is clamped to [1 / max_scale, max_scale].
  double max_scale = 4.0;
  // Window grid of the records (and of label agreement), and the exact-mapping grid step as
  // in SynthesisOptions.
  int window_px = 32;
  int mapping_grid_px = 8;

  void Check() const;
};

}  // namespace viewseq
