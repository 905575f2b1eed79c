#include "engine/geometry/alignment.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "engine/core/error.h"
#include "engine/core/rng.h"

namespace viewseq {
namespace {

Sim3d KnownSim3() {
  Sim3d sim;
  sim.scale = 2.5;
  sim.rotation =
      Eigen::Quaterniond(Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()));
  sim.translation = Eigen::Vector3d(3, -1, 7);
  return sim;
}

// A planar loop with some height change, 60 poses 1 m apart, facing along the path.
std::vector<Rigid3d> LoopTrajectory() {
  std::vector<Rigid3d> poses;
  for (int i = 0; i < 60; ++i) {
    const double angle = 2 * kPi * i / 60.0;
    const Eigen::Vector3d position(9.55 * std::cos(angle), 9.55 * std::sin(angle),
                                   0.5 * std::sin(3 * angle));
    poses.push_back(WorldFromCamFromHeading(position, angle + kPi / 2));
  }
  return poses;
}

TEST(Alignment, UmeyamaRecoversAKnownSim3) {
  Rng rng = MakeRng(DefaultSeed(), 31);
  std::uniform_real_distribution<double> uniform(-5, 5);
  const Sim3d truth = KnownSim3();
  std::vector<Eigen::Vector3d> source, target;
  for (int i = 0; i < 100; ++i) {
    source.emplace_back(uniform(rng), uniform(rng), uniform(rng));
    target.push_back(truth * source.back());
  }
  const Sim3d estimate = UmeyamaAlignment(source, target, true);
  EXPECT_NEAR(estimate.scale, truth.scale, 1e-10);
  EXPECT_LT(estimate.rotation.angularDistance(truth.rotation), 1e-10);
  EXPECT_LT((estimate.translation - truth.translation).norm(), 1e-9);
  EXPECT_LT(AlignmentRmse(source, target, estimate), 1e-9);

  // SE3 on a rigid copy: scale stays 1 and the fit is exact.
  std::vector<Eigen::Vector3d> rigid_target;
  Sim3d rigid = truth;
  rigid.scale = 1;
  for (const auto& p : source) rigid_target.push_back(rigid * p);
  const Sim3d se3 = UmeyamaAlignment(source, rigid_target, false);
  EXPECT_EQ(se3.scale, 1.0);
  EXPECT_LT(se3.rotation.angularDistance(truth.rotation), 1e-10);
  EXPECT_LT(AlignmentRmse(source, rigid_target, se3), 1e-9);
}

TEST(Alignment, UmeyamaWithNoiseAndReflectionCase) {
  Rng rng = MakeRng(DefaultSeed(), 32);
  std::uniform_real_distribution<double> uniform(-5, 5);
  std::normal_distribution<double> noise(0, 0.01);
  const Sim3d truth = KnownSim3();
  std::vector<Eigen::Vector3d> source, target;
  for (int i = 0; i < 500; ++i) {
    source.emplace_back(uniform(rng), uniform(rng), uniform(rng));
    target.push_back(truth * source.back() + Eigen::Vector3d(noise(rng), noise(rng), noise(rng)));
  }
  const Sim3d estimate = UmeyamaAlignment(source, target, true);
  EXPECT_NEAR(estimate.scale, truth.scale, 1e-3);
  EXPECT_LT(estimate.rotation.angularDistance(truth.rotation), 1e-3);
  // RMSE of 3D noise with sigma 0.01 per axis is 0.0173.
  EXPECT_NEAR(AlignmentRmse(source, target, estimate), 0.0173, 0.002);
  // A mirrored target: the best proper rotation is returned, never a reflection.
  std::vector<Eigen::Vector3d> mirrored;
  for (const auto& p : source) mirrored.emplace_back(-p.x(), p.y(), p.z());
  const Sim3d proper = UmeyamaAlignment(source, mirrored, false);
  EXPECT_NEAR(proper.rotation.toRotationMatrix().determinant(), 1.0, 1e-12);
}

TEST(Alignment, UmeyamaRefusesBadInput) {
  EXPECT_THROW(UmeyamaAlignment({{0, 0, 0}}, {{1, 1, 1}, {2, 2, 2}}, true), InputError);
  EXPECT_THROW(UmeyamaAlignment({{0, 0, 0}}, {{1, 1, 1}}, true), ComputationError);
  EXPECT_THROW(UmeyamaAlignment({{1, 1, 1}, {1, 1, 1}}, {{0, 0, 0}, {1, 0, 0}}, true),
               ComputationError);
}

// Perturbing every position by a known offset of length 0.1 m perpendicular to the ground plane,
// alternating up and down, gives an ATE of exactly 0.1 m without alignment, also after a Sim3
// moved the whole estimate (the alignment undoes it; the alternating offsets have zero mean and
// cannot be absorbed).
TEST(Alignment, AteOfAKnownPerturbedTrajectory) {
  const std::vector<Rigid3d> truth = LoopTrajectory();
  std::vector<Rigid3d> perturbed;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    Rigid3d pose = truth[i];
    pose.translation.z() += (i % 2 == 0 ? 0.1 : -0.1);
    perturbed.push_back(pose);
  }
  EXPECT_NEAR(AlignTrajectories(perturbed, truth, AlignmentKind::kNone).ate_rmse_m, 0.1, 1e-12);

  const Sim3d elsewhere = KnownSim3();
  std::vector<Rigid3d> moved;
  for (const Rigid3d& pose : perturbed) moved.push_back(elsewhere.TransformPose(pose));
  const TrajectoryAlignment sim3 = AlignTrajectories(moved, truth, AlignmentKind::kSim3);
  EXPECT_NEAR(sim3.ate_rmse_m, 0.1, 2e-3);
  EXPECT_NEAR(sim3.truth_from_estimate.scale, 1 / elsewhere.scale, 1e-3);
  // The aligned poses' orientations match the truth as well.
  for (std::size_t i = 0; i < truth.size(); ++i) {
    EXPECT_LT(sim3.aligned_estimate[i].rotation.angularDistance(truth[i].rotation), 1e-3);
  }
  // Without scale the moved estimate cannot be brought back.
  EXPECT_GT(AlignTrajectories(moved, truth, AlignmentKind::kSE3).ate_rmse_m, 1.0);
  EXPECT_THROW(AlignTrajectories(moved, {truth[0]}, AlignmentKind::kSE3), InputError);
}

// An estimate whose every step is 2 % too long and turns 0.1 degree more than the truth per step
// drifts by about 2 % of the distance and 0.1 degree per metre (segments of 10 steps: the
// first pose at least 9.5 m further along the truth).
TEST(Alignment, RelativePoseErrorMeasuresDrift) {
  std::vector<Rigid3d> truth, estimate;
  Rigid3d true_pose, estimated_pose;
  const double step = 1.0;
  for (int i = 0; i < 200; ++i) {
    truth.push_back(true_pose);
    estimate.push_back(estimated_pose);
    const Rigid3d true_step(Eigen::Quaterniond(Eigen::AngleAxisd(0.01, Eigen::Vector3d::UnitY())),
                            Eigen::Vector3d(0, 0, step));
    const Rigid3d estimated_step(
        Eigen::Quaterniond(Eigen::AngleAxisd(0.01 + DegToRad(0.1), Eigen::Vector3d::UnitY())),
        Eigen::Vector3d(0, 0, 1.02 * step));
    true_pose = true_pose * true_step;
    estimated_pose = estimated_pose * estimated_step;
  }
  const RelativePoseError identical = ComputeRelativePoseError(truth, truth, 9.5);
  EXPECT_EQ(identical.segments, 190);
  EXPECT_NEAR(identical.translation_percent, 0, 1e-9);
  EXPECT_NEAR(identical.rotation_deg_per_m, 0, 1e-6);

  const RelativePoseError drift = ComputeRelativePoseError(estimate, truth, 9.5);
  EXPECT_EQ(drift.segments, 190);
  EXPECT_NEAR(drift.rotation_deg_per_m, 0.1, 1e-6);
  // Over 10 m the 1 degree heading error adds lateral error (about 0.5 * 10 m * 0.0175 = 9 cm),
  // so the translation error is between the 2 % length error and 2 % + 1 %.
  EXPECT_GT(drift.translation_percent, 2.0);
  EXPECT_LT(drift.translation_percent, 3.0);

  EXPECT_EQ(ComputeRelativePoseError(estimate, truth, 1000).segments, 0);
  EXPECT_THROW(ComputeRelativePoseError(estimate, truth, 0), InputError);
}

}  // namespace
}  // namespace viewseq
