// The fill rules beyond the paper's: the front surface of a window's points, the line of
// sight of the source, depth from neighbouring windows, and the method presets.
#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/synthesis/view_synthesizer.h"

namespace viewseq {
namespace {

const Camera kCamera = Camera::PinholeFromHfov(64, 48, 60.0);

// A world point at `depth_m` along the new camera's (identity pose) ray through `pixel`.
Eigen::Vector3d PointAt(double u, double v, double depth_m) {
  const Eigen::Vector3d ray = kCamera.Unproject(Eigen::Vector2d(u, v));
  return ray / ray.z() * depth_m;
}

Keyframe PinholeKeyframe(int id, const Eigen::Vector3d& centre) {
  Keyframe k;
  k.id = id;
  k.camera = kCamera;
  k.world_from_cam = Rigid3d(Eigen::Matrix3d::Identity(), centre);
  return k;
}

std::shared_ptr<KeyframeImages> GreyImages(std::size_t count) {
  return std::make_shared<KeyframeImages>(
      std::vector<cv::Mat>(count, cv::Mat(48, 64, CV_8UC3, cv::Scalar::all(128))));
}

SynthesisOptions Options() {
  SynthesisOptions o;
  o.camera = kCamera;
  o.window_px = 16;
  o.mapping_grid_px = 4;
  return o;
}

constexpr int kWindow = 1 * 4 + 1;  // column 1, row 1 of the 4x3 grid

// Six points of a crown 5 m away in front of six of a facade 20 m away, all in one window.
Map CrownBeforeFacade() {
  Map map;
  map.keyframes = {PinholeKeyframe(0, Eigen::Vector3d(0, 0, -1))};
  for (int i = 0; i < 6; ++i) {
    map.points.push_back({PointAt(18 + i, 20, 5.0)});
    map.points.push_back({PointAt(18 + i, 27, 20.0)});
  }
  return map;
}

TEST(SynthesisRules, FrontSurfaceTakesTheNearerObject) {
  const Map map = CrownBeforeFacade();
  SynthesisOptions mean = Options();
  mean.window_depth = WindowDepth::kMean;
  const GeneratedView a = ViewSynthesizer(map, GreyImages(1), mean).Generate(Rigid3d());
  EXPECT_NEAR(a.windows[kWindow].plane_depth_m, 12.5, 1e-6);
  SynthesisOptions front = Options();
  front.window_depth = WindowDepth::kFrontSurface;
  const GeneratedView b = ViewSynthesizer(map, GreyImages(1), front).Generate(Rigid3d());
  EXPECT_EQ(b.windows[kWindow].point_count, 12);
  EXPECT_NEAR(b.windows[kWindow].plane_depth_m, 5.0, 1e-4);
  EXPECT_EQ(b.windows[kWindow].rule, FillRule::kHomography);
  // A lone near point (less than a quarter of the window's points) is not a surface.
  Map outlier = map;
  outlier.points.clear();
  for (int i = 0; i < 7; ++i) outlier.points.push_back({PointAt(18 + i, 27, 20.0)});
  outlier.points.push_back({PointAt(20, 20, 3.0)});
  const GeneratedView c = ViewSynthesizer(outlier, GreyImages(1), front).Generate(Rigid3d());
  EXPECT_NEAR(c.windows[kWindow].plane_depth_m, 20.0, 1e-4);
}

TEST(SynthesisRules, LineOfSightSkipsASourceThatSeesSomethingInFront) {
  // Keyframe 0 stands right behind the new view (closest in direction); keyframe 1 to the
  // side. Points of a pole stand between keyframe 0 and the window's patch.
  Map map;
  map.keyframes = {PinholeKeyframe(0, Eigen::Vector3d(0, 0, -2)),
                   PinholeKeyframe(1, Eigen::Vector3d(1.5, 0, 0))};
  std::vector<Eigen::Vector3d> patch;
  for (int i = 0; i < 6; ++i) patch.push_back(PointAt(18 + i, 18 + i, 10.0));
  for (const Eigen::Vector3d& p : patch) map.points.push_back({p});
  const Eigen::Vector3d k0(0, 0, -2);
  for (const Eigen::Vector3d& p : patch) map.points.push_back({k0 + 0.1 * (p - k0)});
  SynthesisOptions off = Options();
  off.line_of_sight_candidates = 0;
  const GeneratedView a = ViewSynthesizer(map, GreyImages(2), off).Generate(Rigid3d());
  EXPECT_EQ(a.windows[kWindow].source_keyframe, 0);
  SynthesisOptions on = Options();
  on.line_of_sight_candidates = 4;
  const GeneratedView b = ViewSynthesizer(map, GreyImages(2), on).Generate(Rigid3d());
  EXPECT_EQ(b.windows[kWindow].source_keyframe, 1);
  EXPECT_NEAR(b.windows[kWindow].plane_depth_m, 10.0, 1e-4);
}

TEST(SynthesisRules, EmptyWindowTakesTheDepthItsNeighboursAgreeOn) {
  // Points at 8 m in the eight windows around window (1, 1), none in it.
  Map map;
  map.keyframes = {PinholeKeyframe(0, Eigen::Vector3d(0, 0, -1))};
  for (int row = 0; row < 3; ++row) {
    for (int col = 0; col < 3; ++col) {
      if (row == 1 && col == 1) continue;
      map.points.push_back({PointAt(col * 16 + 8, row * 16 + 8, 8.0)});
    }
  }
  SynthesisOptions o = Options();
  o.neighbour_depth_min = 3;
  const GeneratedView view = ViewSynthesizer(map, GreyImages(1), o).Generate(Rigid3d());
  const WindowRecord& w = view.windows[kWindow];
  EXPECT_EQ(w.point_count, 0);
  EXPECT_EQ(w.rule, FillRule::kNeighbourDepth);
  EXPECT_NEAR(w.plane_depth_m, 8.0, 1e-4);
  EXPECT_STREQ(FillRuleName(w.rule), "neighbour_depth");
  EXPECT_EQ(FillRuleFromName("neighbour_depth"), FillRule::kNeighbourDepth);
  // Disagreeing neighbours (8 m and 30 m) leave the window to the sky rule.
  map.points[4] = {PointAt(2 * 16 + 8, 1 * 16 + 8, 30.0)};  // window (2, 1)
  const GeneratedView mixed = ViewSynthesizer(map, GreyImages(1), o).Generate(Rigid3d());
  EXPECT_NE(mixed.windows[kWindow].rule, FillRule::kNeighbourDepth);
}

TEST(SynthesisRules, EmptyWindowBetweenTwoPlanesOfItsRowTakesTheirInterpolatedDepth) {
  // Row 1 of the 4x3 grid: planes at 8 m in column 0 and 9 m in column 3, nothing between.
  Map map;
  map.keyframes = {PinholeKeyframe(0, Eigen::Vector3d(0, 0, -1))};
  map.points.push_back({PointAt(8, 24, 8.0)});
  map.points.push_back({PointAt(56, 24, 9.0)});
  SynthesisOptions o = Options();
  const GeneratedView off = ViewSynthesizer(map, GreyImages(1), o).Generate(Rigid3d());
  EXPECT_NE(off.windows[kWindow].rule, FillRule::kNeighbourDepth);
  o.neighbour_bracket_reach = 3;
  const GeneratedView view = ViewSynthesizer(map, GreyImages(1), o).Generate(Rigid3d());
  EXPECT_EQ(view.windows[kWindow].rule, FillRule::kNeighbourDepth);
  EXPECT_NEAR(view.windows[kWindow].plane_depth_m, 8.0 + 1.0 / 3.0, 1e-4);
  EXPECT_NEAR(view.windows[kWindow + 1].plane_depth_m, 8.0 + 2.0 / 3.0, 1e-4);
  // Out of reach, or disagreeing (8 m and 30 m), the windows keep the sky rule.
  o.neighbour_bracket_reach = 1;
  const GeneratedView short_reach = ViewSynthesizer(map, GreyImages(1), o).Generate(Rigid3d());
  EXPECT_NE(short_reach.windows[kWindow].rule, FillRule::kNeighbourDepth);
  o.neighbour_bracket_reach = 3;
  map.points[1] = {PointAt(56, 24, 30.0)};
  const GeneratedView mixed = ViewSynthesizer(map, GreyImages(1), o).Generate(Rigid3d());
  EXPECT_NE(mixed.windows[kWindow].rule, FillRule::kNeighbourDepth);
}

TEST(SynthesisRules, MethodPresets) {
  SynthesisOptions paper = Options();
  ApplySynthesisMethod(SynthesisMethod::kPaper, &paper);
  EXPECT_EQ(paper.source_choice, SourceChoice::kNearest);
  EXPECT_EQ(paper.window_depth, WindowDepth::kMean);
  EXPECT_EQ(paper.line_of_sight_candidates, 0);
  EXPECT_FALSE(paper.sky_from_nearest_panorama);
  EXPECT_EQ(paper.sky_visibility_candidates, 0);
  EXPECT_EQ(paper.window_px, 16);  // untouched
  SynthesisOptions ours = paper;
  ApplySynthesisMethod(SynthesisMethod::kOurs, &ours);
  const SynthesisOptions defaults;
  EXPECT_EQ(ours.source_choice, defaults.source_choice);
  EXPECT_EQ(ours.window_depth, defaults.window_depth);
  EXPECT_EQ(ours.line_of_sight_candidates, defaults.line_of_sight_candidates);
  EXPECT_EQ(ours.sky_visibility_candidates, defaults.sky_visibility_candidates);
  EXPECT_EQ(SynthesisMethodFromName("paper"), SynthesisMethod::kPaper);
  EXPECT_STREQ(SynthesisMethodName(SynthesisMethod::kOurs), "ours");
  EXPECT_THROW(SynthesisMethodFromName("best"), InputError);
  SynthesisOptions bad = Options();
  bad.front_surface_gap = 1.0;
  EXPECT_THROW(bad.Check(), OptionsError);
  bad = Options();
  bad.plane_fit_min_points = 2;
  EXPECT_THROW(bad.Check(), OptionsError);
}

}  // namespace
}  // namespace viewseq
