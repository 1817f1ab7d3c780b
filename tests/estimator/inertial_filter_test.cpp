// Tests for estimator/src/inertial_filter.cpp: the information-weighted
// fusion of two pose estimates against its closed form, and the updates
// that condition the state on a pose and on a velocity.
#include <cmath>

#include <gtest/gtest.h>

#include "gauntlet/core/frames.h"
#include "gauntlet/estimator/inertial_filter.h"
#include "gauntlet/estimator/scan_registration.h"

namespace gauntlet::estimator {
namespace {

TEST(FusePoses, IsTheInformationWeightedMeanPerAxis) {
  // Two estimates 0.3 m apart along x and 0.02 rad apart in yaw, with
  // diagonal informations: per axis the mean is (Λa a + Λb b) / (Λa + Λb)
  // and the variance 1 / (Λa + Λb) (the rotation is small: first order).
  const Pose a = Pose::Identity();
  const Pose b = MakePose(ExpSO3(Eigen::Vector3d(0, 0, 0.02)), Eigen::Vector3d(0.3, 0, 0));
  Vector6d la, lb;
  la << 100, 100, 100, 1e4, 1e4, 1e4;
  lb << 300, 1, 1, 1e4, 1e4, 3e4;
  const FusedPose f = FusePoses(a, la.asDiagonal(), b, lb.asDiagonal());
  const Vector6d d = PoseMinus(f.X_WB, a);
  EXPECT_NEAR(d(0), 0.3 * 300.0 / 400.0, 1e-3);  // 0.225 m
  EXPECT_NEAR(d(1), 0.0, 1e-9);
  EXPECT_NEAR(d(5), 0.02 * 3e4 / 4e4, 1e-5);     // 0.015 rad
  EXPECT_NEAR(f.covariance(0, 0), 1.0 / 400.0, 1e-12);
  EXPECT_NEAR(f.covariance(1, 1), 1.0 / 101.0, 1e-12);
  EXPECT_NEAR(f.covariance(5, 5), 1.0 / 4e4, 1e-15);
}

// A filter moving at 1 m/s along x, level and unaccelerated (no static
// window), after 0.1 s of IMU samples at 200 Hz.
EstimatorContext MovingContext() {
  EstimatorContext c;
  c.gyro_noise_density = 1e-4;
  c.accel_noise_density = 1e-3;
  c.gyro_random_walk = 1e-5;
  c.accel_random_walk = 1e-4;
  c.initial_position_sigma_m = 0.1;
  c.v_WB0_W = Eigen::Vector3d(1, 0, 0);
  return c;
}

ImuSample Feed(InertialFilter& filter) {
  ImuSample s;
  s.a_I = -GravityW();
  for (int k = 0; k <= 20; ++k) {
    s.t = k * 5'000'000;
    EXPECT_TRUE(filter.AddImu(s));
  }
  return s;
}

TEST(InertialFilter, ConditioningOnAPoseMovesThePoseAndTakesItsCovariance) {
  InertialFilter filter(MovingContext(), 0.5);
  const ImuSample s = Feed(filter);
  EXPECT_FALSE(filter.AddImu(s));  // not after the previous sample
  ASSERT_TRUE(filter.initialised());
  // 0.1 s at 1 m/s along x.
  EXPECT_NEAR(filter.PredictedPose().translation().x(), 0.1, 1e-9);
  const InertialPosePrior prior = filter.PosePrior();
  EXPECT_NEAR(prior.covariance(0, 0), prior.covariance(1, 1), 1e-9);
  const Pose target = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.12, 0.01, 0.0));
  const Matrix6d cov = Matrix6d::Identity() * 1e-6;
  const int resets = filter.resets();
  filter.ConditionOnPose(target, cov);
  EXPECT_EQ(filter.resets(), resets + 1);
  EXPECT_NEAR((filter.PredictedPose().translation() - target.translation()).norm(), 0.0, 1e-12);
  const StateEstimate e = filter.Estimate();
  ASSERT_TRUE(e.covariance.has_value());
  EXPECT_NEAR((*e.covariance)(0, 0), 1e-6, 1e-9);
  EXPECT_EQ(e.status, EstimatorStatus::kOk);
}

// The pose inflation adds σ_p² to each position variance and σ_r² to each
// attitude variance of the prior and the estimate (the IMU sits at the
// body's origin here, so the error state's blocks are the pose's), leaves
// the pose itself alone, and goes away when set to zero.
TEST(InertialFilter, PoseInflationWidensThePriorByItsVariances) {
  InertialFilter filter(MovingContext(), 0.5);
  Feed(filter);
  const InertialPosePrior before = filter.PosePrior();
  const Matrix6d estimate_before = *filter.Estimate().covariance;
  filter.SetPoseInflation(0.3, 0.01);
  const InertialPosePrior wide = filter.PosePrior();
  Vector6d added;
  added << 0.09, 0.09, 0.09, 1e-4, 1e-4, 1e-4;
  EXPECT_LT((wide.covariance - before.covariance - Matrix6d(added.asDiagonal())).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(wide.X_WB.isApprox(before.X_WB, 0.0));
  EXPECT_NEAR((*filter.Estimate().covariance)(2, 2) - estimate_before(2, 2), 0.09, 1e-12);
  EXPECT_NEAR((*filter.Estimate().covariance)(5, 5) - estimate_before(5, 5), 1e-4, 1e-12);
  filter.SetPoseInflation(0.0, 0.0);
  EXPECT_EQ(filter.PosePrior().covariance, before.covariance);
}

// The velocity update is a scalar Kalman update on each direction it
// measures: v⁺ = v + k (z − v) with k = P / (P + R). Two measurements of
// variances R1 and R2 on fresh filters give k1 and k2; P from the first,
// P = k1 R1 / (1 − k1), must predict the second. Directions the information
// does not hold are not touched, and no information changes nothing.
TEST(InertialFilter, AVelocityUpdateIsTheKalmanUpdateOnTheDirectionsItMeasures) {
  const Eigen::Vector3d z(1.3, 0.0, 0.0);
  const auto gain = [&](double variance) {
    InertialFilter filter(MovingContext(), 0.5);
    Feed(filter);
    const Eigen::Vector3d before = filter.Estimate().v_WB_W;
    Eigen::Matrix3d information = Eigen::Matrix3d::Zero();
    information(0, 0) = 1.0 / variance;
    filter.ConditionOnVelocity(z, information);
    const Eigen::Vector3d after = filter.Estimate().v_WB_W;
    EXPECT_NEAR(after.y(), before.y(), 1e-12);  // y and z are not measured
    EXPECT_NEAR(after.z(), before.z(), 1e-12);
    return (after.x() - before.x()) / (z.x() - before.x());
  };
  const double r1 = 1e-4, r2 = 4e-3;
  const double k1 = gain(r1), k2 = gain(r2);
  ASSERT_GT(k1, 0.0);
  ASSERT_LT(k1, 1.0);
  const double P = k1 * r1 / (1.0 - k1);
  EXPECT_NEAR(k2, P / (P + r2), 1e-9);
  EXPECT_NEAR(gain(1e-14), 1.0, 1e-6);  // an exact measurement is taken whole

  InertialFilter filter(MovingContext(), 0.5);
  Feed(filter);
  const StateEstimate before = filter.Estimate();
  const int resets = filter.resets();
  filter.ConditionOnVelocity(z, Eigen::Matrix3d::Zero());
  EXPECT_EQ(filter.resets(), resets);
  EXPECT_EQ(filter.Estimate().v_WB_W, before.v_WB_W);
  EXPECT_EQ(*filter.Estimate().covariance, *before.covariance);
}

// Information in a rotated frame measures only its own directions: a
// measurement along (1, 1, 0)/√2 leaves the orthogonal horizontal direction
// (1, −1, 0)/√2 where it was.
TEST(InertialFilter, AVelocityUpdateInARotatedFrameLeavesTheOtherDirections) {
  InertialFilter filter(MovingContext(), 0.5);
  Feed(filter);
  const Eigen::Vector3d u = Eigen::Vector3d(1, 1, 0).normalized(), w = Eigen::Vector3d(1, -1, 0).normalized();
  const Eigen::Vector3d before = filter.Estimate().v_WB_W;
  filter.ConditionOnVelocity(Eigen::Vector3d(2.0, 2.0, 0.0), 1e14 * u * u.transpose());
  const Eigen::Vector3d after = filter.Estimate().v_WB_W;
  EXPECT_NEAR(u.dot(after), u.dot(Eigen::Vector3d(2.0, 2.0, 0.0)), 1e-6);
  EXPECT_NEAR(w.dot(after), w.dot(before), 1e-9);
}

}  // namespace
}  // namespace gauntlet::estimator
