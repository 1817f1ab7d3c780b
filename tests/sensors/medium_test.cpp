// Tests for sensors/environment/src/medium.cpp.
//
// Every expectation is an independent closed form worked out by hand below:
// chord lengths of rays through boxes, spheres and cylinders, the integral of
// a linear falloff ramp, Kim's exponent at each branch. Geometric results are
// exact up to rounding, so those tolerances are 1e-12 m (a few ulps of the
// metres involved).
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gauntlet/core/error.h"
#include "gauntlet/core/time.h"
#include "gauntlet/sensors/medium.h"

namespace gauntlet::sensors {
namespace {

using ::testing::HasSubstr;

constexpr double kExact = 1e-12;  // m or 1/m · m: rounding only
constexpr double kLn20 = 2.995732273553991;

const Eigen::Vector3d kX = Eigen::Vector3d::UnitX();
const Eigen::Vector3d kZ = Eigen::Vector3d::UnitZ();

MediumVolume Box(const Eigen::Vector3d& center, const Eigen::Vector3d& half, double alpha) {
  MediumVolume v;
  v.name = "box";
  v.shape = VolumeShape::kBox;
  v.center_W = center;
  v.half_extents_m = half;
  v.alpha_550_per_m = alpha;
  v.from = 0;
  v.to = FromSeconds(100.0);
  return v;
}

MediumVolume Sphere(const Eigen::Vector3d& center, double radius, double alpha) {
  MediumVolume v = Box(center, Eigen::Vector3d::Ones(), alpha);
  v.name = "sphere";
  v.shape = VolumeShape::kSphere;
  v.radius_m = radius;
  return v;
}

MediumVolume Cylinder(const Eigen::Vector3d& center, double radius, double half_height,
                      double alpha) {
  MediumVolume v = Box(center, Eigen::Vector3d::Ones(), alpha);
  v.name = "cylinder";
  v.shape = VolumeShape::kCylinder;
  v.radius_m = radius;
  v.half_height_m = half_height;
  return v;
}

MediumState StateOf(std::vector<MediumVolume> volumes, Timestamp t = 0) {
  return Medium(std::move(volumes)).At(t);
}

// Optical depth at 550 nm (α = α_550 there, whatever the kind).
double Depth(const MediumState& state, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir,
             double length) {
  return state.OpticalDepth(origin, dir, length, kVisibleWavelengthNm);
}

double SegmentSum(const std::vector<AlphaSegment>& segments) {
  double sum = 0.0;
  for (const AlphaSegment& s : segments) sum += s.alpha * (s.s1 - s.s0);
  return sum;
}

// -------------------------------------------------------------------- box

TEST(MediumTest, RayAlongAxisThroughBoxCrossesTwiceTheHalfExtent) {
  // Box x in [4, 6]: chord 2 m at α = 0.5 1/m.
  const MediumState state = StateOf({Box({5, 0, 0}, {1, 2, 3}, 0.5)});
  EXPECT_NEAR(Depth(state, Eigen::Vector3d::Zero(), kX, 100.0), 1.0, kExact);
  std::vector<AlphaSegment> segments;
  state.Segments(Eigen::Vector3d::Zero(), kX, 100.0, kVisibleWavelengthNm, segments);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_NEAR(segments[0].s0, 4.0, kExact);
  EXPECT_NEAR(segments[0].s1, 6.0, kExact);
  EXPECT_DOUBLE_EQ(segments[0].alpha, 0.5);
  // Transmittance through it: exp(-α L) with L the chord.
  EXPECT_NEAR(std::exp(-Depth(state, Eigen::Vector3d::Zero(), kX, 100.0)), std::exp(-0.5 * 2.0),
              kExact);
}

TEST(MediumTest, ObliqueRayThroughBoxHasTheHandComputedChord) {
  // Box x in [-2, 2], y in [-1, 1]. From (-4, -0.5) along (4, 1)/√17:
  // x = -4 + 4t/√17 reaches -2 at t = √17/2 (y = 0 there, inside), and
  // y = -0.5 + t/√17 reaches 1 at t = 3√17/2 where x = 2. Chord √17.
  const MediumState state = StateOf({Box({0, 0, 0}, {2, 1, 1}, 1.0)});
  const Eigen::Vector3d dir = Eigen::Vector3d(4, 1, 0).normalized();
  EXPECT_NEAR(Depth(state, {-4, -0.5, 0}, dir, 100.0), std::sqrt(17.0), kExact);
}

TEST(MediumTest, RaysParallelToBoxFacesAreExactAndNeverNaN) {
  const MediumState state = StateOf({Box({0, 0, 0}, {2, 1, 1}, 1.0)});
  // Parallel to the y and z slabs, inside them: the whole x extent.
  EXPECT_NEAR(Depth(state, {-10, 0.5, -0.5}, kX, 100.0), 4.0, kExact);
  // Parallel, outside the y slab: a miss, 0 rather than NaN.
  const double miss = Depth(state, {-10, 5, 0}, kX, 100.0);
  EXPECT_FALSE(std::isnan(miss));
  EXPECT_EQ(miss, 0.0);
  // Along z, inside x and y: the z extent.
  EXPECT_NEAR(Depth(state, {0.3, 0.2, -10}, kZ, 100.0), 2.0, kExact);
}

TEST(MediumTest, RayStartingInsideBoxCountsOnlyTheWayOut) {
  // From the centre to the +x face: half extent 2 m.
  const MediumState state = StateOf({Box({0, 0, 0}, {2, 1, 1}, 0.25)});
  EXPECT_NEAR(Depth(state, Eigen::Vector3d::Zero(), kX, 100.0), 0.25 * 2.0, kExact);
}

TEST(MediumTest, SegmentIsClippedToTheQueriedLength) {
  // Box x in [4, 6] queried to 4.5 m: 0.5 m inside. Behind the origin: none.
  const MediumState state = StateOf({Box({5, 0, 0}, {1, 1, 1}, 1.0)});
  EXPECT_NEAR(Depth(state, Eigen::Vector3d::Zero(), kX, 4.5), 0.5, kExact);
  EXPECT_EQ(Depth(state, Eigen::Vector3d::Zero(), -kX, 100.0), 0.0);
  EXPECT_EQ(Depth(state, Eigen::Vector3d::Zero(), kX, 3.9), 0.0);
  // A zero-length segment holds nothing, even inside.
  EXPECT_EQ(Depth(state, {5, 0, 0}, kX, 0.0), 0.0);
  std::vector<AlphaSegment> segments{{1, 2, 3}};
  state.Segments({5, 0, 0}, kX, 0.0, kVisibleWavelengthNm, segments);
  EXPECT_TRUE(segments.empty());
}

// -------------------------------------------------------------------- sphere

TEST(MediumTest, SphereChordsAreTwiceTheHalfChord) {
  // r = 2 m at (10, 0, 0). Through the centre: 2r = 4. Offset d = 1.2:
  // 2 √(r² - d²) = 2 √2.56 = 3.2. From the centre: r. Tangent (d = r) and
  // beyond: nothing.
  const MediumState state = StateOf({Sphere({10, 0, 0}, 2.0, 1.0)});
  EXPECT_NEAR(Depth(state, Eigen::Vector3d::Zero(), kX, 100.0), 4.0, kExact);
  EXPECT_NEAR(Depth(state, {0, 1.2, 0}, kX, 100.0), 3.2, kExact);
  EXPECT_NEAR(Depth(state, {10, 0, 0}, kX, 100.0), 2.0, kExact);
  EXPECT_EQ(Depth(state, {0, 2.0, 0}, kX, 100.0), 0.0);
  EXPECT_EQ(Depth(state, {0, 3.0, 0}, kX, 100.0), 0.0);
}

TEST(MediumTest, DistantSmallSphereKeepsItsChord) {
  // A 0.1 m sphere 10 km away: the stable quadratic keeps 2r to 1e-9 m
  // (the naive root loses ~1e-8 of 1e4).
  const MediumState state = StateOf({Sphere({1e4, 0, 0}, 0.1, 1.0)});
  EXPECT_NEAR(Depth(state, Eigen::Vector3d::Zero(), kX, 2e4), 0.2, 1e-9);
}

// -------------------------------------------------------------------- cylinder

TEST(MediumTest, CylinderChordsFollowTheSideOrTheCaps) {
  // r = 1, half height 2, axis z through the origin.
  const MediumState state = StateOf({Cylinder({0, 0, 0}, 1.0, 2.0, 1.0)});
  // Horizontal through the axis: 2r.
  EXPECT_NEAR(Depth(state, {-5, 0, 0.5}, kX, 100.0), 2.0, kExact);
  // Horizontal, 0.6 m off the axis: 2 √(1 - 0.36) = 1.6.
  EXPECT_NEAR(Depth(state, {-5, 0.6, 0.5}, kX, 100.0), 1.6, kExact);
  // Along the axis (parallel to the side): cap to cap, 2 hh = 4.
  EXPECT_NEAR(Depth(state, {0.5, 0, -10}, kZ, 100.0), 4.0, kExact);
  // Parallel to the axis outside the radius: none.
  EXPECT_EQ(Depth(state, {1.5, 0, -10}, kZ, 100.0), 0.0);
  // Through the centre along (0.8, 0, 0.6): the side at t = r / 0.8 = 1.25
  // before the caps at hh / 0.6 = 3.33, so 2.5. Along (0.28, 0, 0.96): the
  // caps at hh / 0.96 = 2.0833 before the side at 1 / 0.28 = 3.57, so 4.1667.
  const Eigen::Vector3d side(0.8, 0, 0.6);
  EXPECT_NEAR(Depth(state, -10.0 * side, side, 100.0), 2.5, kExact);
  const Eigen::Vector3d caps(0.28, 0, 0.96);
  EXPECT_NEAR(Depth(state, -10.0 * caps, caps, 100.0), 2.0 * 2.0 / 0.96, kExact);
}

// -------------------------------------------------------------------- everywhere

TEST(MediumTest, EverywhereFillsTheWholeRay) {
  MediumVolume fog = Box({0, 0, 0}, {1, 1, 1}, 0.02);
  fog.shape = VolumeShape::kEverywhere;
  fog.falloff_m = 5.0;  // no boundary: ignored
  const MediumState state = StateOf({fog});
  EXPECT_NEAR(Depth(state, {100, -3, 7}, Eigen::Vector3d(0, 0.6, 0.8), 40.0), 0.02 * 40.0, kExact);
  std::vector<AlphaSegment> segments;
  state.Segments({100, -3, 7}, kX, 40.0, kVisibleWavelengthNm, segments);
  ASSERT_EQ(segments.size(), 1u);
  EXPECT_EQ(segments[0].s0, 0.0);
  EXPECT_EQ(segments[0].s1, 40.0);
}

// -------------------------------------------------------------------- falloff

TEST(MediumTest, LinearFalloffAlongABoxAxisLosesHalfTheBandPerEdge) {
  // Box x in [8, 12], falloff f = 0.5 m, α = 1. On the x axis the depth to
  // the boundary is 2 - |x - 10|, so the density ramps linearly over each
  // 0.5 m band: ∫ = α (4 - 2 · f/2) = 3.5. The midpoint rule is exact for a
  // linear ramp, so the stepwise segments must match to rounding.
  MediumVolume v = Box({10, 0, 0}, {2, 2, 2}, 1.0);
  v.falloff_m = 0.5;
  const MediumState state = StateOf({v});
  EXPECT_NEAR(Depth(state, Eigen::Vector3d::Zero(), kX, 100.0), 3.5, kExact);
  std::vector<AlphaSegment> segments;
  state.Segments(Eigen::Vector3d::Zero(), kX, 100.0, kVisibleWavelengthNm, segments);
  // 8 steps of f/8 in each band and the core.
  ASSERT_EQ(segments.size(), 17u);
  for (int k = 0; k < 8; ++k) {
    EXPECT_NEAR(segments[static_cast<std::size_t>(k)].alpha, (k + 0.5) / 8.0, kExact);
    EXPECT_NEAR(segments[static_cast<std::size_t>(k)].s1 - segments[static_cast<std::size_t>(k)].s0,
                0.5 / 8.0, kExact);
  }
  EXPECT_NEAR(segments[8].s0, 8.5, kExact);
  EXPECT_NEAR(segments[8].s1, 11.5, kExact);
  EXPECT_EQ(segments[8].alpha, 1.0);
  EXPECT_NEAR(SegmentSum(segments), 3.5, kExact);
}

TEST(MediumTest, CurvedFalloffMatchesItsIntegralWithinTheMidpointBound) {
  // Sphere r = 2, f = 0.5, α = 1, ray at offset b = 1 from the centre. With
  // s along the chord from its middle, ρ = √(b² + s²), the density in the
  // band is (r - ρ)/f. The chord ends at s_out = √(r² - b²), the core at
  // s_in = √((r-f)² - b²), and with G(s) = ∫ρ ds = ½ (s ρ + b² asinh(s/b)):
  //   ∫α = α [2 s_in + (2/f) (r (s_out - s_in) - (G(s_out) - G(s_in)))].
  // The midpoint rule errs by at most Δ³/24 max|g''| per step of Δ, with
  // g'' = -α b² / (f ρ³) and ρ >= r - f in the band.
  const double r = 2.0, f = 0.5, b = 1.0, alpha = 1.0;
  MediumVolume v = Sphere({10, 0, 0}, r, alpha);
  v.falloff_m = f;
  const MediumState state = StateOf({v});
  const double s_out = std::sqrt(r * r - b * b);
  const double s_in = std::sqrt((r - f) * (r - f) - b * b);
  const auto G = [b](double s) {
    return 0.5 * (s * std::sqrt(b * b + s * s) + b * b * std::asinh(s / b));
  };
  const double exact = alpha * (2.0 * s_in + (2.0 / f) * (r * (s_out - s_in) - (G(s_out) - G(s_in))));
  const double band = s_out - s_in;
  const double steps = std::ceil(band / (f / 8.0));
  const double step = band / steps;
  const double g2_max = alpha * b * b / (f * std::pow(r - f, 3));
  const double bound = 2.0 * steps * std::pow(step, 3) / 24.0 * g2_max;  // ≈ 1.1e-4
  const double depth = Depth(state, {0, b, 0}, kX, 100.0);
  EXPECT_NEAR(depth, exact, bound);
  // The band does cost something: the same ray without falloff is longer.
  EXPECT_LT(depth, alpha * 2.0 * s_out - 0.1);
}

TEST(MediumTest, AlphaAtFollowsTheDensityRamp) {
  MediumVolume v = Box({0, 0, 0}, {2, 2, 2}, 0.8);
  v.falloff_m = 0.5;
  const MediumState state = StateOf({v});
  EXPECT_DOUBLE_EQ(state.AlphaAt({0, 0, 0}, kVisibleWavelengthNm), 0.8);
  // 0.25 m inside the x face: half density.
  EXPECT_NEAR(state.AlphaAt({1.75, 0, 0}, kVisibleWavelengthNm), 0.4, kExact);
  EXPECT_EQ(state.AlphaAt({2.5, 0, 0}, kVisibleWavelengthNm), 0.0);
}

// -------------------------------------------------------------------- time

TEST(MediumTest, DensityRampsLinearlyInAndOut) {
  // Exists in [10, 30) s, 4 s ramp in, 6 s ramp out; box x in [4, 6], α = 1.
  MediumVolume v = Box({5, 0, 0}, {1, 1, 1}, 1.0);
  v.from = FromSeconds(10.0);
  v.to = FromSeconds(30.0);
  v.ramp_in_s = 4.0;
  v.ramp_out_s = 6.0;
  const Medium medium({v});
  const auto depth_at = [&](double t_s) {
    return Depth(medium.At(FromSeconds(t_s)), Eigen::Vector3d::Zero(), kX, 100.0);
  };
  EXPECT_TRUE(medium.At(FromSeconds(9.0)).empty());
  EXPECT_NEAR(depth_at(12.0), 0.5 * 2.0, kExact);   // mid ramp in
  EXPECT_NEAR(depth_at(11.0), 0.25 * 2.0, kExact);  // quarter way
  EXPECT_NEAR(depth_at(20.0), 2.0, kExact);         // plateau
  EXPECT_NEAR(depth_at(27.0), 0.5 * 2.0, kExact);   // mid ramp out: (30 - 27) / 6
  EXPECT_TRUE(medium.At(FromSeconds(30.0)).empty());  // `to` is excluded
  EXPECT_TRUE(medium.At(FromSeconds(10.0)).empty());  // ramp starts at 0
}

TEST(MediumTest, VolumeDriftsWithTheWind) {
  // Box at (10, 0, 0), half 1, wind 2 m/s along y from t = 5 s: at 8 s its
  // centre is at (10, 6, 0).
  MediumVolume v = Box({10, 0, 0}, {1, 1, 1}, 1.0);
  v.from = FromSeconds(5.0);
  v.wind_mps_W = {0, 2, 0};
  const MediumState state = Medium({v}).At(FromSeconds(8.0));
  EXPECT_NEAR(Depth(state, {0, 6, 0}, kX, 100.0), 2.0, kExact);
  EXPECT_EQ(Depth(state, {0, 0, 0}, kX, 100.0), 0.0);
  EXPECT_NEAR(state.AlphaAt({10, 6.9, 0}, kVisibleWavelengthNm), 1.0, kExact);
}

// -------------------------------------------------------------------- overlaps

TEST(MediumTest, OverlappingVolumesAddTheirAlpha) {
  // A: x in [4, 8], α 1. B: x in [6, 10], α 2. Along x: [4, 6) α 1,
  // [6, 8) α 3, [8, 10) α 2; ∫ = 2 + 6 + 4 = 12.
  const MediumState state =
      StateOf({Box({6, 0, 0}, {2, 1, 1}, 1.0), Box({8, 0, 0}, {2, 1, 1}, 2.0)});
  std::vector<AlphaSegment> segments;
  state.Segments(Eigen::Vector3d::Zero(), kX, 100.0, kVisibleWavelengthNm, segments);
  ASSERT_EQ(segments.size(), 3u);
  const double expected[3][3] = {{4, 6, 1}, {6, 8, 3}, {8, 10, 2}};
  for (std::size_t k = 0; k < 3; ++k) {
    EXPECT_NEAR(segments[k].s0, expected[k][0], kExact) << k;
    EXPECT_NEAR(segments[k].s1, expected[k][1], kExact) << k;
    EXPECT_NEAR(segments[k].alpha, expected[k][2], kExact) << k;
  }
  EXPECT_NEAR(Depth(state, Eigen::Vector3d::Zero(), kX, 100.0), 12.0, kExact);
  EXPECT_NEAR(state.AlphaAt({7, 0, 0}, kVisibleWavelengthNm), 3.0, kExact);
}

TEST(MediumTest, AlphaAfterOverlapsCarriesNoRoundingResidue) {
  // 0.1 + 0.2 - 0.1 - 0.2 is 5.6e-17 in doubles, not 0: a volume after the
  // overlap must still read its own α exactly.
  const MediumState state = StateOf({Box({6, 0, 0}, {2, 1, 1}, 0.1), Box({8, 0, 0}, {2, 1, 1}, 0.2),
                                     Box({20, 0, 0}, {1, 1, 1}, 1e-3)});
  std::vector<AlphaSegment> segments;
  state.Segments(Eigen::Vector3d::Zero(), kX, 100.0, kVisibleWavelengthNm, segments);
  ASSERT_EQ(segments.size(), 4u);
  EXPECT_EQ(segments[3].alpha, 1e-3);
  EXPECT_NEAR(segments[3].s0, 19.0, kExact);
}

TEST(MediumTest, SegmentsAreOrderedDisjointAndSumToTheOpticalDepth) {
  // Random rays through overlapping volumes with falloff: the pieces are
  // ordered, disjoint, α > 0, and Σ α Δs equals OpticalDepth to 1e-12
  // relative (both walk the same pieces; only the summation order differs).
  MediumVolume a = Box({5, 0, 0}, {2, 1.5, 1}, 0.7);
  a.falloff_m = 0.4;
  MediumVolume b = Sphere({6, 0.5, 0}, 1.8, 1.3);
  b.falloff_m = 0.6;
  MediumVolume c = Cylinder({4, -0.5, 0}, 1.2, 1.0, 0.2);
  MediumVolume fog = Box({0, 0, 0}, {1, 1, 1}, 0.01);
  fog.shape = VolumeShape::kEverywhere;
  const MediumState state = StateOf({a, b, c, fog});
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<AlphaSegment> segments;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d origin(uniform(rng), 0.5 * uniform(rng), 0.5 * uniform(rng));
    const Eigen::Vector3d dir = Eigen::Vector3d(1.0, 0.3 * uniform(rng), 0.3 * uniform(rng)).normalized();
    state.Segments(origin, dir, 20.0, kLidarWavelengthNm, segments);
    for (std::size_t k = 0; k < segments.size(); ++k) {
      EXPECT_GT(segments[k].alpha, 0.0);
      EXPECT_LT(segments[k].s0, segments[k].s1);
      if (k > 0) {
        EXPECT_LE(segments[k - 1].s1, segments[k].s0);
      }
    }
    const double depth = state.OpticalDepth(origin, dir, 20.0, kLidarWavelengthNm);
    EXPECT_NEAR(SegmentSum(segments), depth, 1e-12 * depth) << trial;
  }
}

TEST(MediumTest, SegmentsClearTheOutputAndEmptyStateReturnsNothing) {
  const MediumState empty;
  EXPECT_TRUE(empty.empty());
  std::vector<AlphaSegment> segments{{0, 1, 1}};
  empty.Segments(Eigen::Vector3d::Zero(), kX, 10.0, kLidarWavelengthNm, segments);
  EXPECT_TRUE(segments.empty());
  EXPECT_EQ(empty.OpticalDepth(Eigen::Vector3d::Zero(), kX, 10.0, kLidarWavelengthNm), 0.0);
  // A volume with α = 0 is not live.
  EXPECT_TRUE(StateOf({Box({5, 0, 0}, {1, 1, 1}, 0.0)}).empty());
}

TEST(MediumTest, MayReachIsFalseOnlyWhereNoVolumesBoundingBoxReaches) {
  // Box [4, 6] x [-1, 1] x [-1, 1], sphere of radius 1 about (0, 10, 0),
  // cylinder r = 1, half height 2 about (0, -10, 0). Query boxes that
  // overlap each bounding box by 1 cm, and ones 1 cm clear of all three.
  const MediumState state = StateOf({Box({5, 0, 0}, {1, 1, 1}, 1.0), Sphere({0, 10, 0}, 1.0, 1.0),
                                     Cylinder({0, -10, 0}, 1.0, 2.0, 1.0)});
  const auto reach = [&](const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
    return state.MayReach(lo, hi);
  };
  EXPECT_TRUE(reach({0, -0.5, -0.5}, {4.01, 0.5, 0.5}));    // into the box's x face
  EXPECT_FALSE(reach({0, -0.5, -0.5}, {3.99, 0.5, 0.5}));   // short of it
  EXPECT_TRUE(reach({-0.5, 8.99, -0.5}, {0.5, 9.01, 0.5}));  // the sphere's bounding box
  EXPECT_FALSE(reach({-0.5, 7.0, -0.5}, {0.5, 8.99, 0.5}));
  EXPECT_TRUE(reach({-0.5, -9.5, 1.99}, {0.5, -9.4, 3.0}));  // the cylinder's cap
  EXPECT_FALSE(reach({-0.5, -9.5, 2.01}, {0.5, -9.4, 3.0}));
  // A box beside all three, and a box enclosing the whole scene.
  EXPECT_FALSE(reach({-3, -3, -3}, {3, 3, 3}));
  EXPECT_TRUE(reach({-20, -20, -20}, {20, 20, 20}));
  // A volume that fills all space reaches everything; an empty state nothing.
  MediumVolume fog = Box({0, 0, 0}, {1, 1, 1}, 0.1);
  fog.shape = VolumeShape::kEverywhere;
  EXPECT_TRUE(StateOf({fog}).MayReach({100, 100, 100}, {101, 101, 101}));
  EXPECT_FALSE(MediumState().MayReach({-1e6, -1e6, -1e6}, {1e6, 1e6, 1e6}));
  // 2000 random rays through the scene: wherever MayReach says no for the
  // box around a ray's segment, Segments finds no medium on it (and both
  // answers occur).
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::vector<AlphaSegment> segments;
  int culled = 0, kept = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d origin = 8.0 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const Eigen::Vector3d dir = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)).normalized();
    const double length = 8.0 * (unit(rng) + 1.0);
    const Eigen::Vector3d end = origin + length * dir;
    state.Segments(origin, dir, length, kLidarWavelengthNm, segments);
    if (state.MayReach(origin.cwiseMin(end), origin.cwiseMax(end))) {
      ++kept;
    } else {
      ++culled;
      EXPECT_TRUE(segments.empty()) << "trial " << trial;
    }
  }
  EXPECT_GT(culled, 100);
  EXPECT_GT(kept, 100);
}

// -------------------------------------------------------------------- wavelength

TEST(MediumTest, VisibilityIsLn20OverAlpha) {
  EXPECT_NEAR(VisibilityFromAlpha(kLn20 / 1000.0), 1000.0, 1e-9);
  EXPECT_NEAR(AlphaFromVisibility(1000.0), 2.995732273553991e-3, 1e-15);
  EXPECT_TRUE(std::isinf(VisibilityFromAlpha(0.0)));
}

TEST(MediumTest, AlphaAtWavelengthFollowsKimAtEachBranch) {
  // (905/550)^(-q) by hand: ln(905/550) = 0.498022.
  //   V = 60 km: q = 1.6,           e^{-0.796835} = 0.450757
  //   V = 20 km: q = 1.3,           e^{-0.647428} = 0.523394
  //   V = 3 km:  q = 0.16·3 + 0.34 = 0.82, e^{-0.408378} = 0.664730
  //   V = 0.8 km: q = 0.3,          e^{-0.149407} = 0.861220
  //   V = 0.4 km: q = 0,            1
  const auto ratio = [](double visibility_km, MediumKind kind) {
    const double alpha = AlphaFromVisibility(visibility_km * 1e3);
    return AlphaAtWavelength(alpha, kLidarWavelengthNm, kind) / alpha;
  };
  EXPECT_NEAR(ratio(60.0, MediumKind::kFog), 0.450757, 1e-6);
  EXPECT_NEAR(ratio(20.0, MediumKind::kFog), 0.523394, 1e-6);
  EXPECT_NEAR(ratio(3.0, MediumKind::kSmoke), 0.664730, 1e-6);
  EXPECT_NEAR(ratio(0.8, MediumKind::kFog), 0.861220, 1e-6);
  EXPECT_NEAR(ratio(0.4, MediumKind::kFog), 1.0, 1e-15);
  // Dust is grey; at 550 nm nothing changes.
  EXPECT_NEAR(ratio(60.0, MediumKind::kDust), 1.0, 1e-15);
  EXPECT_EQ(AlphaAtWavelength(0.01, kVisibleWavelengthNm, MediumKind::kFog), 0.01);
}

TEST(MediumTest, StateScalesEveryWavelengthWithTheDensity) {
  // Fog of V = 3 km (q = 0.82) at half density mid-ramp: α_905 is half the
  // full-density α_905 = α_550 · 0.664730, since q belongs to the fog.
  MediumVolume v = Box({5, 0, 0}, {1, 1, 1}, AlphaFromVisibility(3000.0));
  v.kind = MediumKind::kFog;
  v.ramp_in_s = 2.0;
  const MediumState state = Medium({v}).At(FromSeconds(1.0));
  const double alpha_550 = AlphaFromVisibility(3000.0);
  EXPECT_NEAR(state.AlphaAt({5, 0, 0}, kLidarWavelengthNm), 0.5 * alpha_550 * 0.664730, 1e-9);
  EXPECT_NEAR(state.OpticalDepth(Eigen::Vector3d::Zero(), kX, 10.0, kLidarWavelengthNm),
              2.0 * 0.5 * alpha_550 * 0.664730, 1e-9);
  // Another wavelength goes through the same exponent: (1550/550)^(-0.82).
  EXPECT_NEAR(state.AlphaAt({5, 0, 0}, 1550.0),
              0.5 * alpha_550 * std::pow(1550.0 / 550.0, -0.82), 1e-12);
}

// -------------------------------------------------------------------- validation

std::string ValidationMessage(const MediumVolume& v) {
  try {
    v.Validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(MediumTest, ValidateNamesTheVolumeFieldValueAndRule) {
  MediumVolume v = Box({0, 0, 0}, {2, 2, 2}, 1.0);
  v.name = "smoke_1";
  EXPECT_EQ(ValidationMessage(v), "");

  MediumVolume bad = v;
  bad.alpha_550_per_m = -1.0;
  EXPECT_EQ(ValidationMessage(bad), "smoke_1.alpha_550_per_m = -1: must be >= 0");
  bad.alpha_550_per_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(ValidationMessage(bad), "smoke_1.alpha_550_per_m = nan: must be finite");

  bad = v;
  bad.half_extents_m.y() = 0.0;
  EXPECT_EQ(ValidationMessage(bad), "smoke_1.half_extents_m.y = 0: must be > 0");

  bad = v;
  bad.shape = VolumeShape::kSphere;
  bad.radius_m = -2.0;
  EXPECT_EQ(ValidationMessage(bad), "smoke_1.radius_m = -2: must be > 0");

  bad = v;
  bad.shape = VolumeShape::kCylinder;
  bad.half_height_m = 0.0;
  EXPECT_EQ(ValidationMessage(bad), "smoke_1.half_height_m = 0: must be > 0");

  bad = v;
  bad.falloff_m = 3.0;
  EXPECT_EQ(ValidationMessage(bad),
            "smoke_1.falloff_m = 3: must be <= the smallest half-size of the volume (2 m)");
  bad.falloff_m = -0.1;
  EXPECT_EQ(ValidationMessage(bad), "smoke_1.falloff_m = -0.1: must be >= 0");

  bad = v;
  bad.from = FromSeconds(6.0);
  bad.to = FromSeconds(5.0);
  EXPECT_EQ(ValidationMessage(bad), "smoke_1.to = 5000000000: must be > from (6000000000 ns)");

  bad = v;
  bad.to = FromSeconds(2.0);
  bad.ramp_in_s = 1.5;
  bad.ramp_out_s = 1.5;
  EXPECT_EQ(ValidationMessage(bad), "smoke_1.ramp_in_s + ramp_out_s = 3: must be <= to - from (2 s)");
  bad.ramp_in_s = -1.0;
  EXPECT_EQ(ValidationMessage(bad), "smoke_1.ramp_in_s = -1: must be >= 0");

  bad = v;
  bad.wind_mps_W.x() = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ValidationMessage(bad), HasSubstr("smoke_1.wind_mps_W = [inf, 0, 0]: must be finite"));
}

TEST(MediumTest, MediumValidatesEveryVolume) {
  MediumVolume good = Box({0, 0, 0}, {1, 1, 1}, 1.0);
  MediumVolume bad = good;
  bad.name = "fog_2";
  bad.radius_m = 0.0;
  bad.shape = VolumeShape::kSphere;
  try {
    Medium medium({good, bad});
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("fog_2.radius_m = 0: must be > 0"));
  }
}

}  // namespace
}  // namespace gauntlet::sensors
