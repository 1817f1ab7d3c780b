// Tests for core/src/frames.cpp
#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "gauntlet/core/frames.h"

namespace gauntlet {
namespace {

constexpr double kPi = std::numbers::pi;

// Largest absolute entry of a matrix difference.
double MaxAbs(const Eigen::MatrixXd& m) { return m.cwiseAbs().maxCoeff(); }

// A unit axis that is not aligned with any frame axis.
Eigen::Vector3d OddAxis() { return Eigen::Vector3d(1.0, -2.0, 3.0).normalized(); }

// ---------------------------------------------------------------- Exp / Log

// Rotation vectors from the small-angle branch of ExpSO3 (|φ| < 1e-8) to
// within 1e-9 of π, where the axis of a rotation is hardest to recover.
// LogSO3 goes through Eigen's quaternion, whose largest-diagonal branch stays
// well conditioned near π, so the round trip is exact to rounding relative to
// the angle: measured |Log(Exp(φ)) − φ| ≤ 2.1e-16·|φ| over these cases. The
// tolerance 1e-14·|φ| (about 50 roundings) would still catch a lost digit.
TEST(FramesTest, ExpLogRoundTrip) {
  for (const double angle : {1e-10, 1e-6, 1e-3, 0.5, 2.0, kPi - 1e-3, kPi - 1e-6, kPi - 1e-9}) {
    SCOPED_TRACE(angle);
    const Eigen::Vector3d phi = angle * OddAxis();
    const Eigen::Matrix3d R = ExpSO3(phi);
    // Exp must land on SO(3): RᵀR = I and det R = 1 to rounding (1e-16 per entry).
    EXPECT_LT(MaxAbs(R.transpose() * R - Eigen::Matrix3d::Identity()), 1e-14);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-14);
    EXPECT_LE((LogSO3(R) - phi).norm(), 1e-14 * angle);
    EXPECT_LT(MaxAbs(ExpSO3(LogSO3(R)) - R), 1e-14);
  }
}

// The logarithm returns the rotation vector with angle in [0, π]: a rotation
// by 3π/2 about n is the rotation by π/2 about -n.
TEST(FramesTest, LogReturnsTheShortRotation) {
  const Eigen::Vector3d n = OddAxis();
  const Eigen::Vector3d phi = LogSO3(ExpSO3(1.5 * kPi * n));
  EXPECT_LT((phi - (-0.5 * kPi * n)).norm(), 1e-12);
}

TEST(FramesTest, LogOfIdentityIsZero) {
  EXPECT_EQ(LogSO3(Eigen::Matrix3d::Identity()), Eigen::Vector3d::Zero());
}

// Rodrigues' formula against Eigen's independent AngleAxis implementation;
// both are closed forms in sin and cos, equal to rounding (1e-15 per entry).
TEST(FramesTest, ExpMatchesEigenAngleAxis) {
  for (const double angle : {1e-9, 0.7, 2.5, 3.1}) {
    SCOPED_TRACE(angle);
    const Eigen::Matrix3d expected = Eigen::AngleAxisd(angle, OddAxis()).toRotationMatrix();
    EXPECT_LT(MaxAbs(ExpSO3(angle * OddAxis()) - expected), 1e-14);
  }
  // A rotation about z by 90° maps x to y.
  const Eigen::Vector3d y = ExpSO3(Eigen::Vector3d(0.0, 0.0, 0.5 * kPi)) * Eigen::Vector3d::UnitX();
  EXPECT_LT((y - Eigen::Vector3d::UnitY()).norm(), 1e-15);
}

// ---------------------------------------------------------------- Jacobian

// J_r(φ) is defined by Exp(φ + δ) ≈ Exp(φ) Exp(J_r(φ) δ) (Forster et al. 2017,
// Eq. (7)), so column i is the derivative of Log(Exp(φ)ᵀ Exp(φ + h e_i)) at
// h = 0. A central difference with h = 1e-5 has truncation error
// ~h²·|third derivative| ≈ 1e-10 and rounding error ~1e-16/h = 1e-11
// (measured: ≤ 1e-11). The tolerance 1e-9 is a hundred times that and
// below the gap to the left Jacobian J_r(−φ), which is 8e-8 even at
// |φ| = 1e-7 where the series branch I − ½[φ]× is taken.
TEST(FramesTest, RightJacobianMatchesFiniteDifference) {
  constexpr double kH = 1e-5;
  for (const double angle : {1e-7, 0.3, 1.5, 2.8}) {
    SCOPED_TRACE(angle);
    const Eigen::Vector3d phi = angle * OddAxis();
    const Eigen::Matrix3d R_inv = ExpSO3(phi).transpose();
    Eigen::Matrix3d J_fd;
    for (int i = 0; i < 3; ++i) {
      const Eigen::Vector3d d = kH * Eigen::Vector3d::Unit(i);
      J_fd.col(i) = (LogSO3(R_inv * ExpSO3(phi + d)) - LogSO3(R_inv * ExpSO3(phi - d))) / (2 * kH);
    }
    EXPECT_LT(MaxAbs(RightJacobianSO3(phi) - J_fd), 1e-9);
  }
}

// The closed form against the series J_r = Σ (−[φ]×)^k / (k+1)!, truncated
// after k = 4. The remainder is below θ⁵/720 ≈ 3.4e-6 at θ = 0.3 (measured
// 2.7e-6); the tolerance is 4e-6.
TEST(FramesTest, RightJacobianSeries) {
  const Eigen::Vector3d phi = 0.3 * OddAxis();
  const Eigen::Matrix3d K = Skew(phi);
  const Eigen::Matrix3d series = Eigen::Matrix3d::Identity() - K / 2.0 + K * K / 6.0 -
                                 K * K * K / 24.0 + K * K * K * K / 120.0;
  EXPECT_LT(MaxAbs(RightJacobianSO3(phi) - series), 4e-6);
}

// ---------------------------------------------------------------- RPY

// R = Rz(yaw) Ry(pitch) Rx(roll) built from explicit elementary matrices,
// independent of Eigen's AngleAxis used by FromRollPitchYaw.
Eigen::Matrix3d ExplicitZyx(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Eigen::Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  Ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  Rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return Rz * Ry * Rx;
}

// Angles over the whole range, pitch away from ±π/2 where roll and yaw are
// not separable. atan2 and asin are well conditioned there, so the round trip
// is exact to rounding (measured ≤ 2.2e-16 rad); the tolerance is 1e-14. At
// pitch 1.5 rad asin amplifies rounding by 1/cos(1.5) ≈ 14 (measured
// ≤ 4.9e-15); the tolerance there is 1e-13.
TEST(FramesTest, RollPitchYawRoundTrip) {
  struct Case {
    double roll, pitch, yaw, tol;
  };
  const std::vector<Case> cases = {
      {0.0, 0.0, 0.0, 1e-15},   {0.1, -0.2, 0.3, 1e-14}, {-2.9, 1.0, 3.0, 1e-14},
      {3.1, -1.2, -3.1, 1e-14}, {0.5, 1.5, -1.0, 1e-13}, {-1.0, -1.5, 2.0, 1e-13},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(testing::Message() << c.roll << " " << c.pitch << " " << c.yaw);
    const Eigen::Matrix3d R = FromRollPitchYaw(c.roll, c.pitch, c.yaw);
    EXPECT_LT(MaxAbs(R - ExplicitZyx(c.roll, c.pitch, c.yaw)), 1e-15);
    const Eigen::Vector3d rpy = RollPitchYaw(R);
    EXPECT_NEAR(rpy.x(), c.roll, c.tol);
    EXPECT_NEAR(rpy.y(), c.pitch, c.tol);
    EXPECT_NEAR(rpy.z(), c.yaw, c.tol);
  }
}

// A pure yaw matches RotZ (exact: both use the same sin and cos).
TEST(FramesTest, RotZIsPureYaw) {
  EXPECT_LT(MaxAbs(RotZ(0.8) - FromRollPitchYaw(0.0, 0.0, 0.8)), 1e-15);
  EXPECT_NEAR(RollPitchYaw(RotZ(-2.0)).z(), -2.0, 1e-15);
}

// ---------------------------------------------------------------- WrapAngle

// The range is (-π, π]. Multiples of the double π below 8π are exact doubles
// and the wrap computes fmod on exact multiples, so these are exact.
TEST(FramesTest, WrapAngleEdgeCases) {
  EXPECT_DOUBLE_EQ(WrapAngle(kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(3.0 * kPi), kPi);
  EXPECT_DOUBLE_EQ(WrapAngle(-3.0 * kPi), kPi);
  EXPECT_EQ(WrapAngle(0.0), 0.0);
  EXPECT_EQ(WrapAngle(2.0 * kPi), 0.0);
  EXPECT_EQ(WrapAngle(-2.0 * kPi), 0.0);
  EXPECT_DOUBLE_EQ(WrapAngle(-0.5 * kPi), -0.5 * kPi);
  // Ordinary values: within rounding of one subtraction of 2π (1e-15).
  EXPECT_NEAR(WrapAngle(7.0), 7.0 - 2.0 * kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(-7.0), -7.0 + 2.0 * kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(100.0), 100.0 - 32.0 * kPi, 1e-13);
  // Just inside and just outside -π.
  EXPECT_NEAR(WrapAngle(-kPi + 1e-9), -kPi + 1e-9, 1e-15);
  EXPECT_NEAR(WrapAngle(-kPi - 1e-9), kPi - 1e-9, 1e-15);
}

// ---------------------------------------------------------------- Skew

TEST(FramesTest, SkewIsCrossProduct) {
  const Eigen::Vector3d v(0.3, -1.2, 2.5);
  const Eigen::Vector3d u(-4.0, 0.7, 1.1);
  EXPECT_LT((Skew(v) * u - v.cross(u)).norm(), 1e-15);
  EXPECT_EQ(Skew(v).transpose(), -Skew(v));
  EXPECT_LT((Skew(v) * v).norm(), 1e-15);
}

// ---------------------------------------------------------------- MakePose

TEST(FramesTest, MakePoseFromQuaternionNormalises) {
  const Eigen::Quaterniond q(2.0, 0.0, 0.0, 2.0);  // 90° about z, not unit
  const Pose X = MakePose(q, Eigen::Vector3d(1.0, 2.0, 3.0));
  EXPECT_LT(MaxAbs(X.linear() - RotZ(0.5 * kPi)), 1e-15);
  EXPECT_EQ(X.translation(), Eigen::Vector3d(1.0, 2.0, 3.0));
  // X maps B coordinates to W: the body x axis points along world y.
  EXPECT_LT((X * Eigen::Vector3d::UnitX() - Eigen::Vector3d(1.0, 3.0, 3.0)).norm(), 1e-15);
}

TEST(FramesTest, GravityPointsDown) {
  EXPECT_EQ(GravityW(), Eigen::Vector3d(0.0, 0.0, -9.80665));
}

// Half way between two poses: the mid translation, and the rotation by half
// the relative angle about the same axis (closed form of the geodesic).
TEST(FramesTest, InterpolateFollowsTheGeodesic) {
  const Pose a = MakePose(Eigen::Matrix3d(RotZ(0.2)), Eigen::Vector3d(1.0, 2.0, 3.0));
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  const Pose b = MakePose(Eigen::Matrix3d(RotZ(0.2) * ExpSO3(1.2 * axis)), Eigen::Vector3d(3.0, 0.0, 4.0));
  const Pose mid = Interpolate(a, b, 0.5);
  EXPECT_TRUE(mid.translation().isApprox(Eigen::Vector3d(2.0, 1.0, 3.5), 1e-12));
  EXPECT_TRUE(mid.linear().isApprox(RotZ(0.2) * ExpSO3(0.6 * axis), 1e-12));
  EXPECT_TRUE(Interpolate(a, b, 0.0).matrix().isApprox(a.matrix(), 1e-12));
  EXPECT_TRUE(Interpolate(a, b, 1.0).matrix().isApprox(b.matrix(), 1e-12));
}

}  // namespace
}  // namespace gauntlet
