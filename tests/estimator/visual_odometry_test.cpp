// Tests for estimator/visual: the tracking-Hessian covariance against closed
// forms, and the stereo engine against a room ray-cast analytically in the
// test (five textured planes, a pinhole camera): the relative pose it finds
// is compared with the pose the images were cast from.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "gauntlet/core/frames.h"
#include "gauntlet/estimator/visual/feature_covariance.h"
#include "gauntlet/estimator/visual/stereo_visual_odometry.h"
#include "raycast_room.h"

namespace gauntlet::estimator::visual {
namespace {

// ------------------------------------------------------ feature covariance

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> pixels;
  GreyView view() const { return {pixels.data(), width, height, width}; }
};

template <typename F>
Image Fill(int width, int height, F f) {
  Image im{width, height, std::vector<std::uint8_t>(static_cast<std::size_t>(width * height))};
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      im.pixels[static_cast<std::size_t>(y * width + x)] =
          static_cast<std::uint8_t>(std::clamp(std::lround(f(x, y)), 0L, 255L));
    }
  }
  return im;
}

TEST(FeatureCovariance, QuadraticPatchMatchesTheClosedFormStructureTensor) {
  // I = 100 + g x + c (y − 32)²: central differences are exact for
  // polynomials of degree ≤ 2, so ∇I = (g, 2c (y − 32)) at every sample and
  // G sums them over the window in closed form. The image holds integers
  // (g, c integers), so quantisation adds nothing.
  const double g = 3.0, c = 1.0;
  const Image im = Fill(64, 64, [&](int x, int y) { return 100.0 + g * x + c * (y - 32) * (y - 32); });
  const int h = 4;
  const double u = 30.0, v = 34.0;  // integer: bilinear sampling is exact
  const FeatureCovariance f = ComputeFeatureCovariance(im.view(), u, v, h, 2.0, 0.0);
  double gxx = 0, gxy = 0, gyy = 0;
  for (int j = -h; j <= h; ++j) {
    for (int i = -h; i <= h; ++i) {
      const double gy = 2.0 * c * (v + j - 32);
      gxx += g * g;
      gxy += g * gy;
      gyy += gy * gy;
    }
  }
  EXPECT_DOUBLE_EQ(f.G(0, 0), gxx);
  EXPECT_DOUBLE_EQ(f.G(0, 1), gxy);
  EXPECT_DOUBLE_EQ(f.G(1, 1), gyy);
  ASSERT_TRUE(f.ok());
  // Σ = σ_I² G⁻¹ (no floor), the paper's R_θ Σ_SE(2) R_θᵀ written out.
  Eigen::Matrix2d G;
  G << gxx, gxy, gxy, gyy;
  const Eigen::Matrix2d expected = 4.0 * G.inverse();
  EXPECT_NEAR((f.covariance - expected).norm(), 0.0, 1e-12 * expected.norm());
  EXPECT_NEAR(f.lambda_min + f.lambda_max, gxx + gyy, 1e-9 * (gxx + gyy));
  EXPECT_NEAR(f.lambda_min * f.lambda_max, gxx * gyy - gxy * gxy, 1e-9 * gxx * gyy);
}

TEST(FeatureCovariance, AStraightEdgeIsUnconstrainedAlongItself) {
  // A linear ramp along direction θ: every gradient is the same vector, G
  // has rank one, and the track may slide along the edge. 8-bit rounding
  // of the ramp leaves a little gradient across θ, so λ_min is not exactly
  // zero, but the anisotropy is far beyond the selection's bound (25) and
  // the ellipse's long axis lies along the edge, across the gradient.
  const double theta = 0.6;
  const Image im = Fill(64, 64, [&](int x, int y) { return 128.0 + 4.0 * (std::cos(theta) * (x - 32) + std::sin(theta) * (y - 32)); });
  const FeatureCovariance f = ComputeFeatureCovariance(im.view(), 32.0, 32.0, 4, 2.0, 0.1);
  EXPECT_GT(f.anisotropy(), 100.0);
  EXPECT_NEAR(f.theta_rad, theta, 0.02);
  if (f.ok()) {
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(f.covariance);
    const Eigen::Vector2d long_axis = eig.eigenvectors().col(1);
    EXPECT_NEAR(std::abs(long_axis.dot(Eigen::Vector2d(std::cos(theta), std::sin(theta)))), 0.0, 0.02);
  }
  const VisualOdometryParams defaults;
  EXPECT_GT(f.anisotropy(), defaults.max_anisotropy);
}

TEST(FeatureCovariance, RotatingThePatternRotatesTheEllipse) {
  // Σ_2D,θ = R_θ Σ_SE(2) R_θᵀ: an anisotropic blob rotated by θ has the
  // covariance of the unrotated blob rotated by θ. Bilinear sampling and
  // 8-bit quantisation of a smooth blob leave a few per cent (bound 5 %).
  const auto blob = [](double a, double b) { return 128.0 + 100.0 * std::exp(-(a * a / 50.0 + b * b / 8.0)); };
  const double theta = 0.5;
  const Image straight = Fill(96, 96, [&](int x, int y) { return blob(x - 48.0, y - 48.0); });
  const Image rotated = Fill(96, 96, [&](int x, int y) {
    const double dx = x - 48.0, dy = y - 48.0;
    return blob(std::cos(theta) * dx + std::sin(theta) * dy, -std::sin(theta) * dx + std::cos(theta) * dy);
  });
  const FeatureCovariance a = ComputeFeatureCovariance(straight.view(), 48.3, 47.6, 8, 2.0, 0.0);
  const FeatureCovariance b = ComputeFeatureCovariance(rotated.view(), 48.3, 47.6, 8, 2.0, 0.0);
  ASSERT_TRUE(a.ok() && b.ok());
  Eigen::Matrix2d R;
  R << std::cos(theta), -std::sin(theta), std::sin(theta), std::cos(theta);
  // The sample point is not the blob's centre in the rotated image; compare
  // the shapes (eigenvalues) and the long axis' direction.
  EXPECT_NEAR(b.lambda_min / a.lambda_min, 1.0, 0.05);
  EXPECT_NEAR(b.lambda_max / a.lambda_max, 1.0, 0.05);
  const double axis_a = a.theta_rad, axis_b = b.theta_rad;
  EXPECT_NEAR(std::remainder(axis_b - axis_a - theta, M_PI), 0.0, 0.05);
  const Eigen::Matrix2d predicted = R * a.covariance * R.transpose();
  EXPECT_NEAR((b.covariance - predicted).norm() / predicted.norm(), 0.0, 0.05);
}

// ------------------------------------------------------------ the engine

using testing::raycast_room::kBaseline;
using testing::raycast_room::Pair;
using testing::raycast_room::RenderPair;
using testing::raycast_room::Rig;

Vector6d PoseError(const Pose& estimate, const Pose& truth) {
  const Pose e = truth.inverse() * estimate;
  Vector6d d;
  d << e.translation(), LogSO3(e.linear());
  return d;
}

// The second frame: 15 cm forward, 3 cm right, yawed 2° and pitched 0.5°.
Pose Motion() {
  return MakePose(FromRollPitchYaw(0.0, 0.0, 0.0) * ExpSO3(Eigen::Vector3d(0.5, 2.0, 0.0) * M_PI / 180.0),
                  Eigen::Vector3d(0.03, 0.0, 0.15));
}

TEST(StereoVisualOdometry, RecoversTheRelativePoseOfARayCastRoom) {
  StereoVisualOdometry vo(Rig(), VisualOdometryParams{});
  const Pair a = RenderPair(Pose::Identity());
  const VisualOdometryResult first = vo.Process(0, a.left.data(), a.right.data(), std::nullopt);
  EXPECT_EQ(first.status, VisualStatus::kKeyframe);
  EXPECT_TRUE(first.new_keyframe);
  EXPECT_GT(first.stereo_matched, 100);
  const Pose truth = Motion();
  const Pair b = RenderPair(truth);
  const VisualOdometryResult r = vo.Process(100'000'000, b.left.data(), b.right.data(), std::nullopt);
  ASSERT_EQ(r.status, VisualStatus::kOk);
  EXPECT_EQ(r.keyframe_id, 0);
  EXPECT_GT(r.inliers, 60);
  const Vector6d e = PoseError(r.T_KC, truth);
  // Bounds: disparities to ±0.1 px at 2-6 m put each landmark's depth within
  // a few cm; over ~100 landmarks the pose is good to a few mm and a
  // fraction of a mrad. 5 mm and 1 mrad leave margin.
  EXPECT_LT(e.head<3>().norm(), 5e-3) << e.transpose();
  EXPECT_LT(e.tail<3>().norm(), 1e-3) << e.transpose();
  // The covariance is positive definite and its σ are of the size of the
  // error (not zero, not metres).
  for (int i = 0; i < 6; ++i) {
    EXPECT_GT(r.covariance(i, i), 0.0);
    EXPECT_LT(std::sqrt(r.covariance(i, i)), i < 3 ? 0.02 : 0.005);
  }
  EXPECT_GT(r.information_eigenvalues(0), 0.0);
}

TEST(StereoVisualOdometry, ExposureCompensationKeepsTracksThroughAnExposureChange) {
  // The second frame is taken at half the exposure: every grey level halves.
  // The compensation brings both frames to one mean, so KLT's constant
  // brightness holds again and the pose is recovered as well as before.
  StereoVisualOdometry vo(Rig(), VisualOdometryParams{});
  const Pair a = RenderPair(Pose::Identity());
  vo.Process(0, a.left.data(), a.right.data(), std::nullopt);
  const Pair b = RenderPair(Motion(), 0.5);
  const VisualOdometryResult r = vo.Process(100'000'000, b.left.data(), b.right.data(), std::nullopt);
  ASSERT_EQ(r.status, VisualStatus::kOk);
  EXPECT_NEAR(r.exposure_gain, 110.0 / r.mean_intensity, 1e-9);
  EXPECT_NEAR(r.mean_intensity, 64.0, 4.0);  // half of the texture's mean 128
  const Vector6d e = PoseError(r.T_KC, Motion());
  EXPECT_LT(e.head<3>().norm(), 5e-3) << e.transpose();
  EXPECT_LT(e.tail<3>().norm(), 1e-3) << e.transpose();
}

// The caps hold below the grid's 48 cells too, where the spread pass takes
// one feature a cell: the room offers hundreds of corners and tracks.
TEST(StereoVisualOdometry, FeatureCapsHoldBelowTheGridSize) {
  VisualOdometryParams p;
  p.max_features = 20;
  p.max_selected = 12;
  p.keyframe_min_tracked = 12;
  StereoVisualOdometry vo(Rig(), p);
  const Pair a = RenderPair(Pose::Identity());
  const VisualOdometryResult first = vo.Process(0, a.left.data(), a.right.data(), std::nullopt);
  EXPECT_GT(first.detected, 20);  // 4 × max_features corners are asked for: the cap binds
  EXPECT_LE(first.stereo_matched, 20);
  const Pair b = RenderPair(Motion());
  const VisualOdometryResult r = vo.Process(100'000'000, b.left.data(), b.right.data(), std::nullopt);
  EXPECT_GT(r.tracked, 0);
  EXPECT_LE(r.selected, 12);
}

TEST(StereoVisualOdometry, ATexturelessRoomGivesNoPose) {
  StereoVisualOdometry vo(Rig(), VisualOdometryParams{});
  const Pair a = RenderPair(Pose::Identity(), 1.0, false);
  const VisualOdometryResult first = vo.Process(0, a.left.data(), a.right.data(), std::nullopt);
  EXPECT_EQ(first.stereo_matched, 0);
  const Pair b = RenderPair(Motion(), 1.0, false);
  const VisualOdometryResult r = vo.Process(100'000'000, b.left.data(), b.right.data(), std::nullopt);
  EXPECT_NE(r.status, VisualStatus::kOk);
  EXPECT_EQ(r.inliers, 0);
}

TEST(StereoVisualOdometry, InvalidParametersNameTheField) {
  VisualOdometryParams p;
  p.klt_window_px = 20;
  try {
    StereoVisualOdometry vo(Rig(), p);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("klt_window_px = 20"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("odd"), std::string::npos) << e.what();
  }
  StereoRig mono = Rig();
  mono.baseline_m = 0.0;
  EXPECT_THROW(StereoVisualOdometry(mono, VisualOdometryParams{}), InputError);
}

}  // namespace
}  // namespace gauntlet::estimator::visual
