// Tests for eval/src/metrics.cpp
//
// Every expectation is computed by hand from a trajectory built for it. Where
// a tolerance is not written next to a check it is kTight: the metrics of
// these trajectories are exact in real arithmetic, and 1e-9 leaves room for
// double rounding (relative 1e-16) accumulated over up to 1e5 samples and
// coordinates up to 1e3 m, several orders of magnitude above what is seen.
#include "gauntlet/eval/metrics.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <functional>
#include <numbers>
#include <string>
#include <vector>

#include "gauntlet/core/error.h"
#include "gauntlet/core/rng.h"

namespace gauntlet::eval {
namespace {

constexpr double kTight = 1e-9;
constexpr Timestamp kPeriod = 5'000'000;  // ns, 200 Hz
constexpr double kDegPerRad = 180.0 / std::numbers::pi;

// Ground truth and an estimate sampled at the same instants k·period.
struct TestRun {
  GroundTruthTrajectory truth;
  Trajectory estimate;
};

// Builds n samples with truth(k) and estimate(k) poses, status kOk.
TestRun MakeRun(std::size_t n, const std::function<Pose(std::size_t)>& truth_pose,
                const std::function<Pose(std::size_t)>& estimate_pose, Timestamp period = kPeriod) {
  TestRun run;
  run.truth.reserve(n);
  run.estimate.reserve(n);
  for (std::size_t k = 0; k < n; ++k) {
    const Timestamp t = static_cast<Timestamp>(k) * period;
    GroundTruthState g;
    g.t = t;
    g.X_WB = truth_pose(k);
    run.truth.push_back(g);
    StateEstimate e;
    e.t = t;
    e.X_WB = estimate_pose(k);
    e.status = EstimatorStatus::kOk;
    run.estimate.push_back(e);
  }
  return run;
}

// A non-planar curve (helix with changing heading and attitude), so that
// alignment is well posed: position in metres, k in samples.
Pose HelixPose(std::size_t k) {
  const double s = 0.01 * static_cast<double>(k);
  return MakePose(FromRollPitchYaw(0.1 * std::sin(s), 0.05 * std::cos(2 * s), s),
                  Eigen::Vector3d(5.0 * std::cos(s), 5.0 * std::sin(s), 0.3 * s));
}

// Straight line along world x with `step_m` per sample.
Pose LinePose(std::size_t k, double step_m) {
  return MakePose(Eigen::Matrix3d::Identity(),
                  Eigen::Vector3d(step_m * static_cast<double>(k), 0.0, 0.0));
}

Pose Translate(const Eigen::Vector3d& p) { return MakePose(Eigen::Matrix3d::Identity(), p); }

TEST(AssociateTest, PairsNearestSampleWithinTolerance) {
  // Truth at 1 kHz; estimates 0.4 ms after a truth sample, one at a gap of
  // 3 ms (beyond the 2.5 ms tolerance from every truth sample).
  GroundTruthTrajectory truth;
  for (int k = 0; k <= 10; ++k) {
    GroundTruthState g;
    g.t = k * 1'000'000;
    g.X_WB = Translate(Eigen::Vector3d(k, 0, 0));
    truth.push_back(g);
  }
  Trajectory estimate;
  for (Timestamp t : {Timestamp{400'000}, Timestamp{5'600'000}, Timestamp{13'000'000}}) {
    StateEstimate e;
    e.t = t;
    e.status = EstimatorStatus::kOk;
    estimate.push_back(e);
  }
  const std::vector<PosePair> pairs = Associate(truth, estimate, 2'500'000);
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].t, 0);          // 0.4 ms from sample 0, 0.6 ms from sample 1
  EXPECT_EQ(pairs[1].t, 6'000'000);  // 0.4 ms from sample 6
  EXPECT_DOUBLE_EQ(pairs[1].X_WB_true.translation().x(), 6.0);
}

TEST(AssociateTest, UsesEachTruthSampleOnceAndSkipsUninitialised) {
  GroundTruthTrajectory truth(2);
  truth[0].t = 0;
  truth[1].t = 10'000'000;
  Trajectory estimate(4);
  estimate[0].t = 0;  // kNotInitialized: no pose, skipped
  estimate[1].t = 1'000'000;
  estimate[2].t = 2'000'000;
  estimate[3].t = 9'000'000;
  for (std::size_t k = 1; k < 4; ++k) estimate[k].status = EstimatorStatus::kOk;
  estimate[1].X_WB = Translate(Eigen::Vector3d(1, 0, 0));
  const std::vector<PosePair> pairs = Associate(truth, estimate, 5'000'000);
  // Estimates at 1 ms and 2 ms are both nearest to truth 0: the closer (1 ms) wins.
  ASSERT_EQ(pairs.size(), 2u);
  EXPECT_EQ(pairs[0].t, 0);
  EXPECT_DOUBLE_EQ(pairs[0].X_WB_est.translation().x(), 1.0);
  EXPECT_EQ(pairs[1].t, 10'000'000);
}

TEST(AssociateTest, RejectsUnsortedInputWithItsIndex) {
  GroundTruthTrajectory truth(3);
  truth[0].t = 0;
  truth[1].t = 20;
  truth[2].t = 10;
  try {
    Associate(truth, Trajectory{}, 1);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("truth[2].t = 10 ns"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("must not decrease"));
  }
}

TEST(UmeyamaTest, RecoversRigidTransformExactly) {
  const Pose G = MakePose(FromRollPitchYaw(0.3, -0.2, 2.5), Eigen::Vector3d(10.0, -4.0, 2.0));
  std::vector<Eigen::Vector3d> p_est;
  std::vector<Eigen::Vector3d> p_true;
  for (std::size_t k = 0; k < 500; ++k) {
    p_true.push_back(HelixPose(k).translation());
    p_est.push_back(G.inverse() * p_true.back());
  }
  const Pose X = UmeyamaAlignment(p_est, p_true);
  EXPECT_LT((X.linear() - G.linear()).norm(), kTight);
  EXPECT_LT((X.translation() - G.translation()).norm(), kTight);
}

TEST(UmeyamaTest, NeverReturnsAReflection) {
  // Mirrored points: the best orthogonal map is a reflection; Eq. (39) must
  // still give det R = +1.
  std::vector<Eigen::Vector3d> p_est;
  std::vector<Eigen::Vector3d> p_true;
  for (std::size_t k = 0; k < 100; ++k) {
    const Eigen::Vector3d p = HelixPose(k * 7).translation();
    p_est.push_back(p);
    p_true.push_back(Eigen::Vector3d(p.x(), p.y(), -p.z()));
  }
  EXPECT_NEAR(UmeyamaAlignment(p_est, p_true).linear().determinant(), 1.0, kTight);
}

TEST(MetricsTest, ConstantOffsetIsRemovedByBothAlignments) {
  const Eigen::Vector3d offset(0.3, -0.4, 1.2);
  const TestRun run =
      MakeRun(2000, HelixPose, [&](std::size_t k) { return Translate(offset) * HelixPose(k); });
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_EQ(m.at("pair_count"), 2000.0);
  EXPECT_NEAR(m.at("ate_rmse_m"), 0.0, kTight);
  // The first estimated pose carries the offset too, so origin alignment removes it.
  EXPECT_NEAR(m.at("ate_origin_rmse_m"), 0.0, kTight);
}

TEST(MetricsTest, OffsetAfterTheFirstPoseIsTheOriginAlignedError) {
  // Correct first pose, then a constant offset of norm 1.3 m: origin-aligned
  // error is 0 at k = 0 and 1.3 m at the other n − 1 samples.
  const Eigen::Vector3d offset(0.3, -0.4, 1.2);
  const std::size_t n = 2000;
  const TestRun run = MakeRun(n, HelixPose, [&](std::size_t k) {
    return k == 0 ? HelixPose(k) : Translate(offset) * HelixPose(k);
  });
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  const double norm = offset.norm();  // sqrt(0.09 + 0.16 + 1.44) = 1.3
  EXPECT_NEAR(m.at("ate_origin_rmse_m"), norm * std::sqrt((n - 1.0) / n), kTight);
  EXPECT_NEAR(m.at("max_position_error_m"), norm, kTight);
  EXPECT_NEAR(m.at("endpoint_error_m"), norm, kTight);
  // Umeyama spreads the single outlier over all samples: far below the offset.
  EXPECT_LT(m.at("ate_rmse_m"), 0.1 * norm);
}

TEST(MetricsTest, RigidlyMovedCopyHasZeroError) {
  // The estimate lives in another world frame: X_est = G⁻¹ X_true.
  const Pose G = MakePose(FromRollPitchYaw(0.3, -0.2, 2.5), Eigen::Vector3d(10.0, -4.0, 2.0));
  const TestRun run =
      MakeRun(3000, HelixPose, [&](std::size_t k) { return G.inverse() * HelixPose(k); });
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_NEAR(m.at("ate_rmse_m"), 0.0, kTight);
  EXPECT_NEAR(m.at("ate_origin_rmse_m"), 0.0, kTight);
  EXPECT_NEAR(m.at("rpe_trans_m_per_m"), 0.0, kTight);
  EXPECT_NEAR(m.at("rpe_rot_deg_per_s"), 0.0, 1e-6);  // acos-free angle, rounding ~1e-8 deg
}

TEST(MetricsTest, LinearDriftGivesHandComputedEndpointDrift) {
  // 1 m/s along x for 100 s at 200 Hz; the estimate drifts 0.02 m/s along y.
  // End point: 2 m error over 100 m = 2 %.
  const std::size_t n = 20001;
  const double step = 1.0 / 200.0;  // m per sample
  const TestRun run = MakeRun(
      n, [&](std::size_t k) { return LinePose(k, step); },
      [&](std::size_t k) {
        return Translate(Eigen::Vector3d(0, 0.02 * step * static_cast<double>(k), 0)) *
               LinePose(k, step);
      });
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_NEAR(m.at("distance_m"), 100.0, kTight);
  EXPECT_NEAR(m.at("endpoint_error_m"), 2.0, kTight);
  EXPECT_NEAR(m.at("endpoint_drift_pct"), 2.0, kTight);
  EXPECT_NEAR(m.at("max_position_error_m"), 2.0, kTight);
  // Error 0.02 t at t_k = k h, k = 0..M (M = 20000, h = 5 ms):
  // mean t² = h² M (2M + 1) / 6.
  const double M = 20000.0, h = 0.005;
  EXPECT_NEAR(m.at("ate_origin_rmse_m"), 0.02 * h * std::sqrt(M * (2 * M + 1) / 6.0), kTight);
}

TEST(MetricsTest, EndpointDriftIsNaNWithoutDistance) {
  const TestRun run = MakeRun(
      100, [](std::size_t) { return Pose::Identity(); },
      [](std::size_t k) { return Translate(Eigen::Vector3d(0.001 * k, 0, 0)); });
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_EQ(m.at("distance_m"), 0.0);
  EXPECT_TRUE(std::isnan(m.at("endpoint_drift_pct")));
  EXPECT_TRUE(std::isnan(m.at("rpe_trans_m_per_m")));  // never 1 m of path
  EXPECT_TRUE(std::isnan(m.at("kitti_trans_pct")));
}

TEST(MetricsTest, ScaleErrorGivesKnownRpePerMetreAndPerSecond) {
  // Step 1/256 m per sample (exact in binary, so 1 m is exactly 256 samples)
  // at 200 Hz: 0.78125 m/s. A 1 % scale error makes every pair spaced by d
  // metres err by 0.01 d along x: RPE 0.01 m/m, and 0.01 × 0.78125 m per 1 s.
  const double step = 1.0 / 256.0;
  const double scale = 1.01;
  const TestRun run = MakeRun(
      4001, [&](std::size_t k) { return LinePose(k, step); },
      [&](std::size_t k) { return LinePose(k, scale * step); });
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_NEAR(m.at("rpe_trans_m_per_m"), 0.01, kTight);
  EXPECT_NEAR(m.at("rpe_trans_m_per_s"), 0.01 * 0.78125, kTight);
  EXPECT_NEAR(m.at("rpe_rot_deg_per_m"), 0.0, kTight);
}

TEST(MetricsTest, HeadingDriftGivesKnownRotationRpePerMetre) {
  // Positions exact, heading error growing 0.5 deg per metre of path: the
  // RPE rotation over every 1 m pair is 0.5 deg, over every 1 s pair
  // 0.5 × 0.78125 deg.
  const double step = 1.0 / 256.0;
  const double rate_rad_per_m = 0.5 / kDegPerRad;
  const TestRun run = MakeRun(
      4001, [&](std::size_t k) { return LinePose(k, step); },
      [&](std::size_t k) {
        Pose X = LinePose(k, step);
        X.linear() = RotZ(rate_rad_per_m * step * static_cast<double>(k));
        return X;
      });
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_NEAR(m.at("rpe_rot_deg_per_m"), 0.5, 1e-6);  // angle rounding ~1e-8 rad, in deg
  EXPECT_NEAR(m.at("rpe_rot_deg_per_s"), 0.5 * 0.78125, 1e-6);
}

TEST(MetricsTest, KittiDriftOfAStraight850mPathWithScaleError) {
  // 850 m at 1/128 m per sample (108,801 samples, about a 10-minute run at
  // 200 Hz; an O(n²) segment search would not finish here). Every segment
  // length L is a whole number of samples, so each segment's error is
  // exactly 0.005 L: 0.5 % for every start and length.
  const double step = 1.0 / 128.0;
  const std::size_t n = 850 * 128 + 1;
  const TestRun run = MakeRun(
      n, [&](std::size_t k) { return LinePose(k, step); },
      [&](std::size_t k) { return LinePose(k, 1.005 * step); });
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_NEAR(m.at("distance_m"), 850.0, kTight);
  EXPECT_NEAR(m.at("kitti_trans_pct"), 0.5, kTight);
  EXPECT_NEAR(m.at("kitti_rot_deg_per_100m"), 0.0, kTight);
  EXPECT_NEAR(m.at("endpoint_drift_pct"), 0.5, kTight);
}

TEST(MetricsTest, KittiDriftIsNaNBelow100m) {
  const double step = 1.0 / 128.0;
  const TestRun run = MakeRun(
      99 * 128, [&](std::size_t k) { return LinePose(k, step); },
      [&](std::size_t k) { return LinePose(k, 1.005 * step); });
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_TRUE(std::isnan(m.at("kitti_trans_pct")));
  EXPECT_TRUE(std::isnan(m.at("kitti_rot_deg_per_100m")));
}

// Σ_s (exp(−10(s−0.025)) − exp(−10(s+0.025))) over s = 0.05..0.95 telescopes to
// exp(−0.25) − exp(−9.75) = 0.7787424884076739 (Python, math.exp).
constexpr double kAucWeightSum = 0.7787424884076739;

TEST(RobustnessTest, IdenticalTrajectoriesScoreTheWeightSum) {
  const TestRun run = MakeRun(2000, HelixPose, HelixPose);
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  // F1 = 1 at every τ; per-frame errors are rounding (< 1e-12) against τ ≥ 7.5e-5.
  EXPECT_NEAR(m.at("robustness_rp"), kAucWeightSum, kTight);
  EXPECT_NEAR(m.at("robustness_rr"), kAucWeightSum, kTight);
}

TEST(RobustnessTest, ErrorsAboveTheLargestThresholdScoreZero) {
  // Static truth; the estimate moves 1 m and turns 0.7 rad every frame, both
  // above the largest τ = exp(−0.5) = 0.607.
  const TestRun run = MakeRun(
      500, [](std::size_t) { return Pose::Identity(); },
      [](std::size_t k) {
        return MakePose(RotZ(0.7 * static_cast<double>(k)),
                        Eigen::Vector3d(static_cast<double>(k), 0, 0));
      });
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_EQ(m.at("robustness_rp"), 0.0);
  EXPECT_EQ(m.at("robustness_rr"), 0.0);
}

TEST(RobustnessTest, MissingHalfTheRunHalvesRecall) {
  // 201 truth samples (200 frame-to-frame motions), exact estimates for the
  // first 101 only: 100 errors, all inliers. P = 1, R = 100/200 = 0.5,
  // F1 = 2·0.5/1.5 = 2/3 at every τ.
  TestRun run = MakeRun(201, HelixPose, HelixPose);
  run.estimate.resize(101);
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_NEAR(m.at("robustness_rp"), 2.0 / 3.0 * kAucWeightSum, kTight);
}

TEST(RobustnessTest, AucOfTwoErrorsByHand) {
  // e = 0.1 is an inlier for τ = exp(−10 s) ≥ 0.1, s ≤ 0.230: s = 0.05..0.20.
  // e = 0.001 for s ≤ 0.691: s = 0.05..0.65. With 2 truth motions, F1 = 1 for
  // s ≤ 0.20, 0.5 for s = 0.25..0.65, 0 above. Weights telescope:
  // (e^−0.25 − e^−2.25) + 0.5 (e^−2.25 − e^−6.75) = 0.7255157309800772 (Python).
  EXPECT_NEAR(RobustnessAuc({0.1, 0.001}, 2), 0.7255157309800772, kTight);
  EXPECT_TRUE(std::isnan(RobustnessAuc({}, 2)));
  EXPECT_TRUE(std::isnan(RobustnessAuc({0.1}, 0)));
}

TEST(LieTest, ExpAndLogAreInverse) {
  Vector6d xi;
  xi << 0.4, -1.2, 2.0, 0.3, -0.5, 1.1;
  EXPECT_LT((LogSE3(ExpSE3(xi)) - xi).norm(), kTight);
  xi.tail<3>() *= 1e-5;  // small-angle series branch
  EXPECT_LT((LogSE3(ExpSE3(xi)) - xi).norm(), kTight);
  EXPECT_NEAR(RotationAngle(RotZ(1e-7)), 1e-7, 1e-20);
  EXPECT_NEAR(RotationAngle(RotZ(3.0)), 3.0, kTight);
}

TEST(NeesTest, ErrorsDrawnFromTheReportedCovarianceAverageSix) {
  // δ = [ρ; φ] ~ N(0, Σ) with a correlated Σ = L Lᵀ, applied as the
  // estimators' covariance means it (StateEstimate): p_true = p_est + R_est ρ,
  // R_true = R_est Exp(φ), each written out here. Then eᵀΣ⁻¹e ~ χ²(6): mean
  // 6, variance 12, so the mean of N draws has standard deviation
  // sqrt(12/N) = 0.0245 for N = 20000; tolerance 4σ.
  Eigen::Matrix<double, 6, 6> L = Eigen::Matrix<double, 6, 6>::Zero();
  const Vector6d sd = (Vector6d() << 0.05, 0.03, 0.1, 0.01, 0.02, 0.005).finished();
  for (int r = 0; r < 6; ++r) {
    L(r, r) = sd(r);
    for (int c = 0; c < r; ++c) L(r, c) = 0.3 * sd(r);
  }
  const Matrix6d sigma = L * L.transpose();
  RandomStream rng(7, "eval", "nees");
  const std::size_t n = 20000;
  TestRun run = MakeRun(n, HelixPose, HelixPose);
  for (std::size_t k = 0; k < n; ++k) {
    Vector6d z;
    for (int r = 0; r < 6; ++r) z(r) = rng.Normal();
    const Vector6d d = L * z;
    const Pose& X = run.estimate[k].X_WB;
    const Eigen::Matrix3d R_true = X.linear() * Eigen::AngleAxisd(d.tail<3>().norm(), d.tail<3>().normalized()).toRotationMatrix();
    run.truth[k].X_WB = MakePose(Eigen::Quaterniond(R_true), X.translation() + X.linear() * d.head<3>());
    run.estimate[k].covariance = sigma;
  }
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_EQ(m.at("nees_count"), static_cast<double>(n));
  EXPECT_NEAR(m.at("nees"), 6.0, 4.0 * std::sqrt(12.0 / n));
}

TEST(NeesTest, TranslationErrorInTheEstimatesAxesNotTheTwistsOnes) {
  // The estimate at the origin, the truth 10 m ahead along x and turned
  // 0.2 rad in yaw; Σ = diag(10², 1, 1, 0.01², 0.01², 0.2²). By hand:
  // e = [10, 0, 0, 0, 0, 0.2], eᵀΣ⁻¹e = 1 + 1 = 2. (The SE(3) logarithm
  // would put (9.967, −1.0, 0) m in the translation and give 2.993.)
  TestRun run = MakeRun(3, [](std::size_t) { return Pose::Identity(); }, [](std::size_t) { return Pose::Identity(); });
  Vector6d variances;
  variances << 100.0, 1.0, 1.0, 1e-4, 1e-4, 0.04;
  for (std::size_t k = 0; k < 3; ++k) {
    run.truth[k].X_WB = MakePose(Eigen::Quaterniond(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ())),
                                 Eigen::Vector3d(10.0, 0.0, 0.0));
    run.estimate[k].covariance = Matrix6d(variances.asDiagonal());
  }
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_NEAR(m.at("nees"), 2.0, 1e-12);
}

// A pose whose covariance holds a NaN or an infinity is left out of the
// mean (it states no information), as one that is not positive definite.
TEST(NeesTest, SkipsCovariancesThatAreNotFinite) {
  TestRun run = MakeRun(4, [](std::size_t) { return Pose::Identity(); }, [](std::size_t) { return Pose::Identity(); });
  for (std::size_t k = 0; k < 4; ++k) {
    run.truth[k].X_WB = MakePose(Eigen::Quaterniond::Identity(), Eigen::Vector3d(2.0, 0.0, 0.0));
    run.estimate[k].covariance = Matrix6d::Identity();  // e = [2, 0, ...]: NEES 4
  }
  (*run.estimate[1].covariance)(3, 3) = std::numeric_limits<double>::quiet_NaN();
  (*run.estimate[2].covariance)(0, 0) = std::numeric_limits<double>::infinity();
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_EQ(m.at("nees_count"), 2.0);
  EXPECT_NEAR(m.at("nees"), 4.0, 1e-12);
}

TEST(NeesTest, NaNWithoutCovariance) {
  const TestRun run = MakeRun(10, HelixPose, HelixPose);
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_TRUE(std::isnan(m.at("nees")));
  EXPECT_EQ(m.at("nees_count"), 0.0);
}

// 1 m/s along x for 60 s at 200 Hz, estimate drifting 0.02 m/s along y.
TestRun DriftingLine() {
  const double step = 1.0 / 200.0;
  return MakeRun(
      12001, [&](std::size_t k) { return LinePose(k, step); },
      [&](std::size_t k) {
        return Translate(Eigen::Vector3d(0, 0.02 * step * static_cast<double>(k), 0)) *
               LinePose(k, step);
      });
}

TEST(WindowTest, SubIntervalMeasuresDriftInsideIt) {
  // Window [20 s, 40 s]: origin alignment at 20 s removes the 0.4 m already
  // accumulated; 20 s later the error is 0.4 m over 20 m = 2 %.
  const TestRun run = DriftingLine();
  const auto m = ComputeMetrics(run.truth, run.estimate, {{FromSeconds(20.0), FromSeconds(40.0)}});
  EXPECT_EQ(m.at("pair_count"), 4001.0);  // 20 s × 200 Hz + 1, both ends inclusive
  EXPECT_NEAR(m.at("distance_m"), 20.0, kTight);
  EXPECT_NEAR(m.at("endpoint_error_m"), 0.4, kTight);
  EXPECT_NEAR(m.at("endpoint_drift_pct"), 2.0, kTight);
  EXPECT_NEAR(m.at("max_position_error_m"), 0.4, kTight);
  // The whole run, for contrast: 1.2 m at the end.
  EXPECT_NEAR(ComputeMetrics(run.truth, run.estimate, {}).at("endpoint_error_m"), 1.2, kTight);
}

TEST(WindowTest, DisjointIntervalsAreAlignedSeparatelyAndSummed) {
  // [0, 10 s] and [30 s, 40 s] (given out of order, plus an overlapping copy):
  // 0.2 m over 10 m in each, 0.4 m over 20 m in all = 2 %.
  const TestRun run = DriftingLine();
  const auto m = ComputeMetrics(run.truth, run.estimate,
                                {{FromSeconds(30.0), FromSeconds(40.0)},
                                 {0, FromSeconds(10.0)},
                                 {FromSeconds(32.0), FromSeconds(35.0)}});
  EXPECT_EQ(m.at("pair_count"), 4002.0);
  EXPECT_NEAR(m.at("distance_m"), 20.0, kTight);
  EXPECT_NEAR(m.at("endpoint_error_m"), 0.4, kTight);
  EXPECT_NEAR(m.at("endpoint_drift_pct"), 2.0, kTight);
  EXPECT_NEAR(m.at("max_position_error_m"), 0.2, kTight);
}

TEST(WindowTest, RobustnessCountsOnlyMotionsInsideTheWindow) {
  // Estimate exact before 5 s and wildly off after (1 m per frame); a window
  // on [1 s, 4 s] sees only exact frames: F1 = 1.
  const TestRun run = MakeRun(2001, HelixPose, [](std::size_t k) {
    return k < 1000 ? HelixPose(k)
                    : Translate(Eigen::Vector3d(static_cast<double>(k), 0, 0)) * HelixPose(k);
  });
  const auto in = ComputeMetrics(run.truth, run.estimate, {{FromSeconds(1.0), FromSeconds(4.0)}});
  EXPECT_NEAR(in.at("robustness_rp"), kAucWeightSum, kTight);
  const auto whole = ComputeMetrics(run.truth, run.estimate, {});
  EXPECT_LT(whole.at("robustness_rp"), 0.6 * kAucWeightSum);
}

TEST(WindowTest, EmptyWindowGivesNaNNotZero) {
  const TestRun run = DriftingLine();
  const auto m =
      ComputeMetrics(run.truth, run.estimate, {{FromSeconds(100.0), FromSeconds(200.0)}});
  EXPECT_EQ(m.at("pair_count"), 0.0);
  for (const char* name : {"ate_rmse_m", "ate_origin_rmse_m", "endpoint_drift_pct", "distance_m",
                           "rpe_trans_m_per_m", "robustness_rp", "robustness_rr", "nees"}) {
    EXPECT_TRUE(std::isnan(m.at(name))) << name;
  }
}

TEST(WindowTest, OnePoseGivesNaNNotZero) {
  // A window holding a single sample (a zone the route grazes): the
  // estimate drifts off the truth, yet both alignments would fit one pose
  // exactly and every error would read 0.
  const TestRun run = DriftingLine();
  const Timestamp t = 40 * kPeriod;
  const auto m = ComputeMetrics(run.truth, run.estimate, {{t, t}});
  EXPECT_EQ(m.at("pair_count"), 1.0);
  for (const char* name : {"ate_rmse_m", "ate_origin_rmse_m", "max_position_error_m", "endpoint_error_m",
                           "endpoint_drift_pct", "distance_m"}) {
    EXPECT_TRUE(std::isnan(m.at(name))) << name;
  }
}

TEST(WindowTest, RejectsAnIntervalEndingBeforeItStarts) {
  const TestRun run = DriftingLine();
  try {
    ComputeMetrics(run.truth, run.estimate, {{10, 5}});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("window[0] = [10, 5] ns: an interval must have "
                                               "from <= to"));
  }
}

TEST(MetricOptionsTest, ValidateNamesFieldValueAndRule) {
  MetricOptions options;
  options.rpe_delta_m = -1.0;
  try {
    options.Validate();
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "metrics.rpe_delta_m = -1: must be > 0");
  }
}

TEST(MetricDefinitionsTest, EveryMetricHasADefinitionAndAValue) {
  const TestRun run = MakeRun(10, HelixPose, HelixPose);
  const auto m = ComputeMetrics(run.truth, run.estimate, {});
  const auto& definitions = MetricDefinitions();
  EXPECT_EQ(m.size(), MetricNames().size());
  EXPECT_EQ(definitions.size(), MetricNames().size());
  for (const std::string& name : MetricNames()) {
    EXPECT_TRUE(m.count(name)) << name;
    ASSERT_TRUE(definitions.count(name)) << name;
    EXPECT_FALSE(definitions.at(name).empty()) << name;
  }
}

}  // namespace
}  // namespace gauntlet::eval
