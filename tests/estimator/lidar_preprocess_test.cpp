// Tests for estimator/lidar/src/lidar_preprocess.cpp: the obscurant rule
// against the intensities of DESIGN §3's LiDAR model, range filtering, the
// scene scale and the scan-line shape on rings with known geometry.
#include "gauntlet/estimator/lidar_preprocess.h"

#include <cmath>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

namespace gauntlet::estimator {
namespace {

LidarPoint At(double x, double y, double z, double intensity = 100.0, std::uint16_t ring = 0) {
  LidarPoint p;
  p.x = static_cast<float>(x);
  p.y = static_cast<float>(y);
  p.z = static_cast<float>(z);
  p.intensity = static_cast<float>(intensity);
  p.ring = ring;
  return p;
}

// The presets' intensity scale K (sensors/lidar, DESIGN §3): i = K ρ cos θ / R².
constexpr double kK = 25000.0;

TEST(ObscurantFilterTest, SeparatesMediumReturnsFromHardTargetsByIntensityTimesRangeSquared) {
  const ObscurantFilterParams params;
  // The smoke shell of DESIGN §3: intensity 10.3 at 1.12 m (i R² ≈ 13).
  EXPECT_TRUE(IsObscurantReturn(At(1.12, 0, 0, 10.3), params));
  // Thin fog peaks farther out and weaker: i = 2 at 4 m (i R² = 32).
  EXPECT_TRUE(IsObscurantReturn(At(0, 4, 0, 2.0), params));
  // Thin smoke during a ramp: a stronger soft return, i R² = 350.
  EXPECT_TRUE(IsObscurantReturn(At(1.5, 0, 0, 350.0 / 2.25), params));
  // A dark wall at grazing incidence, ρ cos θ = 0.03, at 3 m: i R² = 750.
  EXPECT_FALSE(IsObscurantReturn(At(3, 0, 0, kK * 0.03 / 9.0), params));
  // A saturated near return (a bright target 0.6 m away) is never smoke.
  EXPECT_FALSE(IsObscurantReturn(At(0.6, 0, 0, 255.0), params));
  // Beyond the near range nothing is classed as an obscurant.
  EXPECT_FALSE(IsObscurantReturn(At(0, 0, 7.0, 1.0), params));
}

TEST(PreprocessTest, DropsOutOfRangeAndObscurantReturnsKeepingTheOrder) {
  std::vector<LidarPoint> points = {At(0.3, 0, 0),       At(2, 0, 0, 200.0),  At(1.1, 0, 0, 10.0),
                                    At(150, 0, 0),       At(0, 5, 0),         At(NAN, 0, 0)};
  const ObscurantFilterParams params;
  const PreprocessStats stats = PreprocessScan(points, 0.5, 120.0, &params);
  EXPECT_EQ(stats.input, 6);
  EXPECT_EQ(stats.out_of_range, 3);  // 0.3 m, 150 m, NaN
  EXPECT_EQ(stats.obscurant, 1);     // the 1.1 m weak return
  EXPECT_EQ(stats.kept, 2);
  ASSERT_EQ(points.size(), 2u);
  EXPECT_EQ(points[0].x, 2.0f);
  EXPECT_EQ(points[1].y, 5.0f);

  std::vector<LidarPoint> again = {At(1.1, 0, 0, 10.0)};
  EXPECT_EQ(PreprocessScan(again, 0.5, 120.0, nullptr).kept, 1);  // no filter: kept
}

TEST(PreprocessTest, MedianRangeAndScaleChoice) {
  std::vector<LidarPoint> points;
  for (int i = 1; i <= 9; ++i) points.push_back(At(0, 0, i));  // ranges 1 … 9
  EXPECT_DOUBLE_EQ(MedianRange(points), 5.0);
  EXPECT_EQ(MedianRange({}), 0.0);

  const AdaptiveScaleParams p;
  // 5 m: voxel 0.2·5 = 1.0, radius 0.5·5 = 2.5, moment scale 5.
  const ScaleChoice mid = ChooseScale(5.0, p);
  EXPECT_DOUBLE_EQ(mid.scan_voxel_m, 1.0);
  EXPECT_DOUBLE_EQ(mid.neighbour_radius_m, 2.5);
  EXPECT_DOUBLE_EQ(mid.moment_scale_m, 5.0);
  // A stairwell and an open field hit the clamps.
  EXPECT_DOUBLE_EQ(ChooseScale(0.5, p).scan_voxel_m, p.min_voxel_m);
  EXPECT_DOUBLE_EQ(ChooseScale(0.5, p).neighbour_radius_m, p.min_radius_m);
  EXPECT_DOUBLE_EQ(ChooseScale(100.0, p).scan_voxel_m, p.max_voxel_m);
  EXPECT_DOUBLE_EQ(ChooseScale(100.0, p).moment_scale_m, p.max_moment_m);
}

TEST(ScanLineShapeTest, StraightRingIsFlatAndARightAngleCornerReadsCos45) {
  // One ring: 11 points along x at y = 2, then 10 more turning along y: a
  // right-angle corner at point 10 with equal spacing on both arms.
  std::vector<LidarPoint> ring;
  for (int i = 0; i <= 10; ++i) ring.push_back(At(-1.0 + 0.1 * i, 2.0, 0.0));
  for (int i = 1; i <= 10; ++i) ring.push_back(At(0.0, 2.0 + 0.1 * i, 0.0));
  const ScanLineShape shape = ComputeScanLineShape(ring, 5);
  ASSERT_EQ(shape.curvature.size(), ring.size());
  // No full window at the ends.
  for (int i : {0, 4, 16, 20}) EXPECT_TRUE(std::isnan(shape.curvature[i])) << i;
  // Straight stretch: the neighbours' differences cancel exactly.
  EXPECT_NEAR(shape.curvature[5], 0.0, 1e-6);
  EXPECT_NEAR(shape.offset_m[5], 0.0, 1e-6);
  // The corner: Σ(p_j − p_i) = 1.5 (−x̂ + ŷ) m, Σ‖p_j − p_i‖ = 3 m, so
  // c = 1.5 √2 / 3 = cos 45°, offset = 1.5 √2 / 10 m.
  EXPECT_NEAR(shape.curvature[10], std::cos(std::numbers::pi / 4.0), 1e-6);
  EXPECT_NEAR(shape.offset_m[10], 0.15 * std::sqrt(2.0), 1e-6);
  EXPECT_TRUE(IsEdge(shape, 10, 0.25, 0.06));
  EXPECT_FALSE(IsEdge(shape, 10, 0.25, 0.3));  // within the noise test's limit
  EXPECT_FALSE(IsEdge(shape, 5, 0.25, 0.0));
}

TEST(ScanLineShapeTest, RingsAreSeparateAndDepthJumpsGiveNoValue) {
  std::vector<LidarPoint> points;
  // Two interleaved rings on two parallel lines; ring 1 jumps to a far wall.
  for (int i = 0; i < 11; ++i) {
    points.push_back(At(0.1 * i, 1.0, 0.0, 100.0, 0));
    points.push_back(At(0.1 * i, i == 8 ? 9.0 : 1.0, 1.0, 100.0, 1));
  }
  const ScanLineShape shape = ComputeScanLineShape(points, 5);
  EXPECT_NEAR(shape.curvature[10], 0.0, 1e-6);         // ring 0, point 5: straight
  EXPECT_TRUE(std::isnan(shape.curvature[11]));        // ring 1, point 5: window holds the jump
}

}  // namespace
}  // namespace gauntlet::estimator
