// Tests for sensors/lidar/src/medium_return.cpp.
//
// Reference is checked against closed forms and a brute-force double sum
// written here; Evaluate (the table and the running-sum path) against
// Reference; and the physics against hand computation. Notation as in
// medium_return.h: L = cτ_H = 5.9958 m, β = 0.046 α / ln 20,
// f(r) = β ξ(r) T²(r) / r² for r <= R0 (the medium cut at the target),
// P(R) = ∫_{max(R-L, 0)}^{min(R, R0)} f(r) sin²(π (R - r)/L) dr,
// strength = π max_{R <= R0 + L/2} P, range = R* - L/2 (in [0.9 m, R0]).
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "gauntlet/sensors/medium.h"
#include "medium_return.h"

namespace gauntlet::sensors::lidar_internal {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kPulseLength = 299'792'458.0 * 20e-9;  // L = cτ_H, m
constexpr double kBetaPerAlpha = 0.046 / 2.995732273553991;

using Segments = std::vector<AlphaSegment>;

// One model for the whole suite (its table takes a few ms to build).
const MediumReturnModel& Model() {
  static const MediumReturnModel model;
  return model;
}

// Brute force, independent of medium_return.cpp: midpoint sums on a 1 mm
// grid r_i = (i + ½) h < R0 (the medium cut at R0) with T² from the running
// optical depth, and P(R_m) = h Σ f_i sin²(π (R_m - r_i) / L) at every node
// R_m = m h <= R0 + L/2. Segment edges and R0 must lie on the 1 mm grid
// (then the midpoint rule sees no jump inside a cell); its error is then
// ~h² f''/24f per cell, and taking R on nodes 1 mm apart costs at most
// ½ P''/P (h/2)² ≈ 1e-7 of the maximum.
SoftReturn BruteForce(const Segments& segments, double hard_range_m) {
  constexpr double h = 1e-3;
  const int cells = static_cast<int>(std::lround(hard_range_m / h));
  const int nodes = static_cast<int>((hard_range_m + 0.5 * kPulseLength) / h);
  const int window = static_cast<int>(kPulseLength / h) + 1;
  std::vector<double> f(static_cast<std::size_t>(cells), 0.0);
  double depth = 0.0;  // ∫_0^{r_i - h/2} α
  for (int i = 0; i < cells; ++i) {
    const double r = (i + 0.5) * h;
    double alpha = 0.0;
    for (const AlphaSegment& s : segments) {
      if (s.s0 <= r && r < s.s1) alpha = s.alpha;
    }
    const double xi = std::clamp((r - 0.9) / 0.1, 0.0, 1.0);
    f[static_cast<std::size_t>(i)] =
        kBetaPerAlpha * alpha * xi * std::exp(-2.0 * (depth + 0.5 * alpha * h)) / (r * r);
    depth += alpha * h;
  }
  std::vector<double> kernel(static_cast<std::size_t>(window));
  for (int d = 0; d < window; ++d) {
    const double u = (d + 0.5) * h;  // R_m - r_i for i = m - 1 - d
    const double s = u < kPulseLength ? std::sin(kPi * u / kPulseLength) : 0.0;
    kernel[static_cast<std::size_t>(d)] = s * s;
  }
  double best = 0.0, best_range = 0.0;
  for (int m = 1; m <= nodes; ++m) {
    double p = 0.0;
    for (int d = std::max(0, m - cells); d < window && m - 1 - d >= 0; ++d) {  // r_i < R0
      p += f[static_cast<std::size_t>(m - 1 - d)] * kernel[static_cast<std::size_t>(d)];
    }
    p *= h;
    if (p > best) best = p, best_range = m * h;
  }
  return {best_range - 0.5 * kPulseLength, kPi * best};
}

// ------------------------------------------------------------ (a) Reference

TEST(MediumReturnTest, ThinSheetReturnsItsIntegralAtItsOwnRange) {
  // A sheet [10, 10.01] m of α = 1 with clear air in front (T² = 1 there):
  // max_R ∫ f sin² = ∫ f · (1 - O((π w / L)²)) = ∫ f (1 - 3e-5) at
  // R* = 10.005 + L/2, and ∫ f = β (1 - e^{-2αw}) / (2α) / r² with r² taken
  // at the centre (the 1/r² curvature and the e^{-2αu} weighting move it by
  // < 1e-5). So strength = π β (1 - e^{-0.02}) / 2 / 10.005² within 1e-4
  // relative, and the sheet reads 10.005 within its half width, 5 mm.
  const Segments sheet{{10.0, 10.01, 1.0}};
  const double expected =
      kPi * kBetaPerAlpha * (1.0 - std::exp(-0.02)) / 2.0 / (10.005 * 10.005);
  for (const SoftReturn& soft : {Model().Reference(sheet, 50.0), Model().Evaluate(sheet, 50.0)}) {
    EXPECT_NEAR(soft.strength, expected, 1e-4 * expected);
    EXPECT_NEAR(soft.range_m, 10.005, 0.005);
  }
}

TEST(MediumReturnTest, SlabFillingThePulseHasTheSinSquaredIntegral) {
  // A slab thick against L with tiny α, far away: ∫_0^L sin²(π u / L) du
  // = L/2, so a window inside the slab gives P ≈ β L / (2 R²) (slab
  // [900, 1100] m, α = 1e-6: 1/r² varies ±0.7 % over the window and
  // T² = e^{-2e-4}, so within 1 %). The peak is where the window has just
  // entered: at R = 900 + L - ε the window lacks ∫_{L-ε}^{L} sin² ≈
  // (π/L)² ε³/3 while 1/R² falls by 2ε/R, which balance at
  // ε = √(L³ / (π² R)) = 0.156 m.
  const Segments slab{{900.0, 1100.0, 1e-6}};
  const SoftReturn soft = Model().Reference(slab, 1100.0);
  const double r_peak = soft.range_m + 0.5 * kPulseLength;
  EXPECT_NEAR(soft.strength, kPi * kBetaPerAlpha * 1e-6 * kPulseLength / 2.0 / (r_peak * r_peak),
              0.01 * soft.strength);
  const double epsilon = std::sqrt(std::pow(kPulseLength, 3) / (kPi * kPi * 903.0));
  EXPECT_NEAR(r_peak, 900.0 + kPulseLength - epsilon, 0.02);
}

TEST(MediumReturnTest, ReferenceMatchesABruteForceDoubleSum) {
  // A profile with a near-sensor haze, a dense layer and a far smoke bank
  // (edges on the 1 mm grid). The brute force is good to ~1e-6 (see
  // BruteForce); Reference (Simpson, 2 mm steps) to better, so 1e-4
  // relative and 2 mm (the brute force's R step and Reference's fine scan).
  const Segments profile{{0.5, 3.0, 0.3}, {3.0, 3.4, 2.0}, {6.0, 9.0, 0.8}};
  const SoftReturn brute = BruteForce(profile, 30.0);
  const SoftReturn reference = Model().Reference(profile, 30.0);
  EXPECT_NEAR(reference.strength, brute.strength, 1e-4 * brute.strength);
  EXPECT_NEAR(reference.range_m, brute.range_m, 0.002);
  // Near targets, where the maximum lies at R* in (R0, R0 + L/2] with the
  // medium cut at R0: the target inside the near haze (2.5 m, the haze,
  // dense layer and bank behind it hidden), dense smoke and a thin fog.
  const auto expect_near = [](const Segments& segments, double r0) {
    const SoftReturn brute_near = BruteForce(segments, r0);
    const SoftReturn reference_near = Model().Reference(segments, r0);
    EXPECT_NEAR(reference_near.strength, brute_near.strength, 1e-4 * brute_near.strength)
        << "R0 " << r0;
    EXPECT_NEAR(reference_near.range_m, brute_near.range_m, 0.002) << "R0 " << r0;
    EXPECT_GT(reference_near.range_m, 0.9) << "R0 " << r0;  // no longer floored at 0
  };
  expect_near(profile, 2.5);
  expect_near({{0.0, 3.0, 2.0}}, 3.0);
  expect_near({{0.0, 1.5, 0.06}}, 1.5);
}

// ------------------------------------------------------------ (b) the table

// In a fog from the sensor the free P (medium not cut) rises to one peak,
// so the table holds the peak (P_peak, R_peak) per α, returned for
// R0 >= R_peak, and below it the cut maximum M(R0) = max_R P with its R*
// (R* in (R0, R_peak]). It interpolates ln J linearly in u = ln α
// (Δu = 0.103) and, below the peak, ln J and R* bilinearly in u and
// v = ln(R0 - 0.9 m) (Δv ≈ 0.03, ≈ 0.12 m in R0 at the peak). The bound
// Δ²/8 · |∂² ln J| is ≈ 0.1 % in u at α ≈ 5 1/m and smaller in v (M is C²
// and flat at the peak); measured ≤ 0.085 % over α 0.005 .. 5 1/m and
// R0 0.92 .. 150 m, range ≤ 0.6 mm (against Reference at 1 mm steps). The
// tolerances, 0.2 % and 3 mm, leave room for Reference's range step here
// (2 mm: ±1 mm).
constexpr double kTableStrength = 2e-3;
constexpr double kTableRange = 0.003;

void ExpectTableMatchesReference(const Segments& fog, double r0) {
  const SoftReturn table = Model().Evaluate(fog, r0);
  const SoftReturn reference = Model().Reference(fog, r0);
  ASSERT_GT(reference.strength, 0.0);
  EXPECT_NEAR(table.strength, reference.strength, kTableStrength * reference.strength)
      << "alpha " << fog[0].alpha << " R0 " << r0;
  EXPECT_NEAR(table.range_m, reference.range_m, kTableRange)
      << "alpha " << fog[0].alpha << " R0 " << r0;
}

TEST(MediumReturnTest, TableMatchesReferenceOverAlphaAndRange) {
  for (const double alpha : {0.005, 0.01, 0.03, 0.1, 0.3, 1.0, 2.0, 5.0}) {
    for (const double r0 : {1.0, 1.5, 2.0, 3.0, 4.0, 4.5, 5.0, 8.0, 20.0, 50.0, 150.0}) {
      ExpectTableMatchesReference({{0.0, r0, alpha}}, r0);
    }
  }
}

TEST(MediumReturnTest, TableMatchesReferenceForNearTargets) {
  // Targets nearer than the free peak (R_peak ≈ 4.1 .. 4.7 m), where the
  // maximum lies beyond R0, including R0 within the table's first column
  // (δ < 1 cm, the thin-sheet scaling) and a fog running on behind the
  // target (cut at R0 like one ending there).
  for (const double alpha : {2.0, 0.5, 0.06}) {
    for (const double r0 : {0.905, 0.93, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0}) {
      ExpectTableMatchesReference({{0.0, r0, alpha}}, r0);
      const SoftReturn beyond = Model().Evaluate({{0.0, 30.0, alpha}}, r0);
      const SoftReturn ending = Model().Evaluate({{0.0, r0, alpha}}, r0);
      EXPECT_EQ(beyond.strength, ending.strength) << "alpha " << alpha << " R0 " << r0;
      EXPECT_EQ(beyond.range_m, ending.range_m) << "alpha " << alpha << " R0 " << r0;
    }
  }
}

TEST(MediumReturnTest, TableRangeFollowsATargetJustShortOfThePeak) {
  // α = 2: R_peak = 4.122 m. Under the old cap R <= R0 a target short of the
  // peak read R0 - L/2; now the echo positions run on to R0 + L/2, and in
  // dense smoke the medium the cut removes (r >= 4 m, where e^{-4r} is
  // e^{-12} below its value at 1 m) changes the peak by 2e-10 (Reference),
  // so every one of these targets reads the free peak's
  // 4.122 - L/2 = 1.124 m, the table's R* for R0 < R_peak meeting R_peak
  // without a step.
  for (const double r0 : {4.0, 4.07, 4.1, 4.12, 4.2, 6.0}) {
    const Segments smoke{{0.0, r0, 2.0}};
    const SoftReturn table = Model().Evaluate(smoke, r0);
    EXPECT_NEAR(table.range_m, Model().Reference(smoke, r0).range_m, kTableRange) << r0;
    EXPECT_NEAR(table.range_m, 4.122 - 0.5 * kPulseLength, 0.002) << r0;
  }
}

TEST(MediumReturnTest, TableScalesAStartInsideTheOverlapGap) {
  // A fog starting at s0 = 0.5 m (< 0.9 m, no return from there) is the
  // homogeneous fog with T² larger by e^{2α s0}; the medium ending at 60 m,
  // beyond every peak, changes nothing either. Same tolerances as above.
  for (const double alpha : {0.02, 1.0}) {
    const Segments fog{{0.5, 60.0, alpha}};
    ExpectTableMatchesReference(fog, 100.0);
  }
}

// ------------------------------------------------------------ (c) general path

// The running sums integrate 0.2 m cells with second-order closed forms
// (medium_return.cpp, Eq. (2)) and find the maximum between nodes with a
// parabola. For the profiles below the error against Reference was measured
// ≤ 1.3e-4 in strength and ≤ 1.3 mm in range (near targets in fog from the
// sensor: ≤ 2.7e-4 and 0.9 mm): tolerances 2e-3 and 0.01 m. Over 3000
// random profiles (as in the last test) it reached 2.5e-4 and 6.4 mm, where a flat maximum sits on a kink of P'' (a segment edge crossing
// the window's end): there the parabola errs by ~h² ΔP''/8, and the range of
// a flat maximum is loosely defined by nature (δR ≈ √(2 δP / |P''|)).
constexpr double kGeneralStrength = 2e-3;
constexpr double kGeneralRange = 0.01;

void ExpectGeneralMatchesReference(const Segments& segments, double r0) {
  const SoftReturn general = Model().Evaluate(segments, r0);
  const SoftReturn reference = Model().Reference(segments, r0);
  ASSERT_GT(reference.strength, 0.0);
  EXPECT_NEAR(general.strength, reference.strength, kGeneralStrength * reference.strength)
      << "R0 " << r0;
  EXPECT_NEAR(general.range_m, reference.range_m, kGeneralRange) << "R0 " << r0;
}

TEST(MediumReturnTest, GeneralPathMatchesReferenceForASmokeBoxAhead) {
  // Box [5, 8] m of α = 1: the target behind it, inside it, and at its near
  // edge + 1 m.
  for (const double r0 : {30.0, 10.0, 7.0, 6.0}) ExpectGeneralMatchesReference({{5.0, 8.0, 1.0}}, r0);
}

TEST(MediumReturnTest, GeneralPathMatchesReferenceForSeveralSegments) {
  ExpectGeneralMatchesReference({{2.0, 4.0, 0.5}, {6.0, 7.0, 2.0}}, 30.0);
  // Fog everywhere with a smoke box in it (as Segments returns it), and a
  // far bank beyond a long clear stretch (the sweep jumps the gap).
  ExpectGeneralMatchesReference({{0.0, 5.0, 0.05}, {5.0, 8.0, 1.05}, {8.0, 60.0, 0.05}}, 60.0);
  ExpectGeneralMatchesReference({{3.0, 100.0, 0.05}}, 100.0);
  ExpectGeneralMatchesReference({{1.5, 2.0, 0.2}, {40.0, 45.0, 3.0}}, 80.0);
}

TEST(MediumReturnTest, GeneralPathMatchesReferenceForNearTargets) {
  // Fog from the sensor split in two so that Evaluate takes the running
  // sums, the second segment running on behind the target (cut at R0), over
  // the near targets of the table's test.
  for (const double alpha : {2.0, 0.5, 0.06}) {
    for (const double r0 : {0.93, 1.0, 1.25, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0}) {
      ExpectGeneralMatchesReference({{0.0, 0.5 * r0, alpha}, {0.5 * r0, 30.0, alpha}}, r0);
    }
  }
  // A smoke box the target stands 1 m inside, and one it stands 0.5 m
  // inside, far out (the 0.5 m before the target reads about its middle,
  // from R* ≈ 6.25 m + L/2, beyond R0).
  ExpectGeneralMatchesReference({{2.0, 8.0, 1.0}}, 3.0);
  ExpectGeneralMatchesReference({{6.0, 8.0, 1.0}}, 6.5);
}

TEST(MediumReturnTest, GeneralPathAgreesWithTheTable) {
  // The same homogeneous fog, split in two segments so that Evaluate takes
  // the running sums: both paths within their tolerances of each other.
  for (const double alpha : {0.01, 0.2, 3.0}) {
    const SoftReturn table = Model().Evaluate({{0.0, 80.0, alpha}}, 80.0);
    const SoftReturn general = Model().Evaluate({{0.0, 20.0, alpha}, {20.0, 80.0, alpha}}, 80.0);
    EXPECT_NEAR(general.strength, table.strength, (kTableStrength + kGeneralStrength) * table.strength)
        << alpha;
    EXPECT_NEAR(general.range_m, table.range_m, kTableRange + kGeneralRange) << alpha;
  }
}

TEST(MediumReturnTest, PeakJustBeforeTheTailKeepsItsParabola) {
  // A thin slab whose flat maximum lies on the last grid node before the
  // sweep's closed-form jump over the medium's tail. That node must still
  // be refined by its neighbours (a rounding tie once made it "exact" at
  // the node: 6.7e-4 low and 0.067 m off).
  ExpectGeneralMatchesReference({{9.0173092298272, 13.438907455410241, 0.02983767436133988}},
                                23.257714274836506);
}

TEST(MediumReturnTest, RandomProfilesMatchReference) {
  // 200 profiles of 1-4 segments, α log-uniform in [0.005, 5] 1/m, lengths
  // 0.05-30 m, gaps up to 10 m, R0 in [1, 100] m; uniform draws from the raw
  // mt19937 stream (its output is specified, unlike the distributions').
  // Tolerances from the sweep described above: 2e-3 and 0.03 m on the
  // running sums, the table's on single fogs from the sensor. Every range
  // lies in [0.9 m, R0].
  std::mt19937 rng(3);
  const auto uniform = [&rng] { return static_cast<double>(rng()) / 4294967296.0; };
  for (int trial = 0; trial < 200; ++trial) {
    const int count = 1 + static_cast<int>(uniform() * 4.0);
    Segments profile;
    double s = uniform() < 0.3 ? 0.0 : 20.0 * uniform();
    for (int k = 0; k < count; ++k) {
      const double length = 0.05 + 30.0 * uniform() * uniform();
      profile.push_back({s, s + length, 0.005 * std::pow(1000.0, uniform())});
      s += length + (uniform() < 0.5 ? 0.0 : 10.0 * uniform());
    }
    const double r0 = 1.0 + 99.0 * uniform();
    const SoftReturn reference = Model().Reference(profile, r0);
    const SoftReturn soft = Model().Evaluate(profile, r0);
    const bool table = profile.size() == 1 && profile[0].s0 <= 0.9;
    EXPECT_NEAR(soft.strength, reference.strength,
                (table ? kTableStrength : kGeneralStrength) * reference.strength) << "trial " << trial;
    EXPECT_NEAR(soft.range_m, reference.range_m, table ? kTableRange : 0.03) << "trial " << trial;
    if (soft.strength > 0.0) {
      EXPECT_LE(soft.range_m, r0) << "trial " << trial;
      EXPECT_GE(soft.range_m, 0.9) << "trial " << trial;
    }
  }
}

// Random media of 2-3 segments (α log-uniform in [0.005, 5] 1/m, gaps
// allowed; a single layer takes the layer table) whose extent from the nearest medium at or beyond the overlap
// start to the last before R0 lies in [extent_min, extent_max]; R0 inside
// the last segment or behind it. Returns the worst relative strength error
// and range error against Reference.
struct Worst {
  double strength = 0.0;
  double range_m = 0.0;
};
Worst CompareOverExtents(double extent_min, double extent_max, int trials, unsigned seed) {
  std::mt19937 rng(seed);
  const auto uniform = [&rng] { return static_cast<double>(rng()) / 4294967296.0; };
  Worst worst;
  for (int trial = 0; trial < trials; ++trial) {
    const double start = 0.9 + 15.0 * uniform() * uniform();
    const double extent = extent_min + (extent_max - extent_min) * uniform();
    const int count = 2 + static_cast<int>(uniform() * 2.0);
    Segments profile;
    // Cut points inside [start, start + extent], alternating medium and gaps
    // (a gap only between segments).
    std::vector<double> cuts{start, start + extent};
    for (int k = 1; k < 2 * count - 1; ++k) cuts.push_back(start + extent * uniform());
    std::sort(cuts.begin(), cuts.end());
    for (int k = 0; k < count; ++k) {
      const double s0 = cuts[static_cast<std::size_t>(2 * k)];
      const double s1 = cuts[static_cast<std::size_t>(std::min(2 * k + 1, 2 * count - 1))];
      if (s1 > s0) profile.push_back({s0, s1, 0.005 * std::pow(1000.0, uniform())});
    }
    if (profile.size() < 2) continue;
    // The target at the medium's end (the cut) or behind it.
    const double r0 = uniform() < 0.5 ? start + extent : start + extent + 20.0 * uniform();
    if (start + extent > r0) continue;
    const SoftReturn reference = Model().Reference(profile, r0);
    const SoftReturn soft = Model().Evaluate(profile, r0);
    if (!(reference.strength > 0.0)) continue;
    worst.strength = std::max(worst.strength, std::abs(soft.strength / reference.strength - 1.0));
    worst.range_m = std::max(worst.range_m, std::abs(soft.range_m - reference.range_m));
  }
  return worst;
}

TEST(MediumReturnTest, CompactMediaHaveTheClosedFormMaximum) {
  // Within L/2 of its nearest part the medium's whole echo is in every
  // window from e to a + L, and P's maximum is the closed form
  // ½ (M0 + |Mz|) (medium_return.cpp, IntegrateCompact): only the 0.2 m
  // pieces' second-order integrals err, and Reference's 2 mm range steps.
  // Measured over these 150 media: 1.9e-4 in strength and 1 mm in range;
  // tolerances 1e-3 and 3 mm.
  const Worst worst = CompareOverExtents(0.05, 0.5 * kPulseLength, 150, 5);
  EXPECT_LT(worst.strength, 1e-3);
  EXPECT_LT(worst.range_m, 0.003);
}

TEST(MediumReturnTest, ModerateMediaMatchReferenceFromTheirPrefixSums) {
  // Beyond L/2 and up to 96 cells (19 m): P at the nodes from prefix sums,
  // refined by a parabola, as the running sums do: measured over these 150
  // media 2.6e-4 and 4 mm; tolerances those of RandomProfilesMatchReference,
  // 2e-3 and 0.03 m (a flat maximum on a kink of P'' is loosely placed).
  const Worst worst = CompareOverExtents(0.5 * kPulseLength, 19.0, 150, 6);
  EXPECT_LT(worst.strength, kGeneralStrength);
  EXPECT_LT(worst.range_m, 0.03);
}

TEST(MediumReturnTest, PathsAgreeAcrossTheCompactLimit) {
  // One smoke layer 1 mm either side of L/2 deep, split in two so that it
  // takes the general path: the closed form and the prefix sums give nearly
  // the same return (the layer differs by 2 mm).
  const auto split = [](double start, double end, double alpha) {
    return Segments{{start, start + 0.2, alpha}, {start + 0.2, end, alpha}};
  };
  for (const double alpha : {0.02, 0.3, 3.0}) {
    for (const double start : {1.5, 4.0, 12.0}) {
      const SoftReturn compact = Model().Evaluate(split(start, start + 0.5 * kPulseLength - 1e-3, alpha), 40.0);
      const SoftReturn prefix = Model().Evaluate(split(start, start + 0.5 * kPulseLength + 1e-3, alpha), 40.0);
      EXPECT_NEAR(compact.strength, prefix.strength, kGeneralStrength * prefix.strength) << alpha << " " << start;
      EXPECT_NEAR(compact.range_m, prefix.range_m, kGeneralRange) << alpha << " " << start;
    }
  }
}

TEST(MediumReturnTest, LayerTableMatchesReference) {
  // A single layer in clear air is read from its table (α 1e-4 .. 5 1/m,
  // start 1 .. 200 m, depth 0.1 m .. L; deeper is the same as L), built
  // from the general path and interpolated trilinearly in ln α, ln s0 and
  // ln ℓ. Over these 300 layers (α 0.005 .. 5 1/m, start log-uniform in
  // 1 .. 200 m, depth 0.1 .. 20 m, the target at the layer's end or behind
  // it) the error was 6.7e-4 in strength (the table reads low where
  // ln J is concave) and 9.6 mm in range (at the flat maxima of thin
  // far layers, as the general path's own): tolerances 2e-3 and 0.03 m, as
  // RandomProfilesMatchReference.
  std::mt19937 rng(11);
  const auto uniform = [&rng] { return static_cast<double>(rng()) / 4294967296.0; };
  for (int trial = 0; trial < 300; ++trial) {
    const double alpha = 0.005 * std::pow(1000.0, uniform());
    const double s0 = std::pow(200.0, uniform());
    const double depth = 0.1 * std::pow(200.0, uniform());
    const double r0 = uniform() < 0.5 ? s0 + depth : s0 + depth + 10.0 * uniform();
    const Segments layer{{s0, s0 + depth, alpha}};
    const SoftReturn reference = Model().Reference(layer, r0);
    const SoftReturn table = Model().Evaluate(layer, r0);
    EXPECT_NEAR(table.strength, reference.strength, kGeneralStrength * reference.strength)
        << "trial " << trial;
    EXPECT_NEAR(table.range_m, reference.range_m, 0.03) << "trial " << trial;
  }
  // At the table's corners and past its last depth, against the same layer
  // split in two (the general path).
  for (const double alpha : {1e-4, 0.3, 5.0}) {
    for (const double s0 : {1.0, 30.0, 200.0}) {
      for (const double depth : {0.1, 4.0, 30.0}) {
        const SoftReturn table = Model().Evaluate({{s0, s0 + depth, alpha}}, s0 + 40.0);
        const SoftReturn general =
            Model().Evaluate({{s0, s0 + 0.05, alpha}, {s0 + 0.05, s0 + depth, alpha}}, s0 + 40.0);
        EXPECT_NEAR(table.strength, general.strength, kGeneralStrength * general.strength)
            << alpha << " " << s0 << " " << depth;
        EXPECT_NEAR(table.range_m, general.range_m, kGeneralRange) << alpha << " " << s0 << " " << depth;
      }
    }
  }
}

TEST(MediumReturnTest, LayerTableStartsWhereTheOverlapIsFull) {
  // With the overlap ramp on [1.5, 3] m the layer table starts at 3 m (its
  // entries assume ξ = 1 over the layer): a layer from 1.2 m takes the
  // general path, and both agree with Reference (the general path's
  // tolerances).
  MediumReturnParams params;
  params.overlap_start_m = 1.5;
  params.overlap_full_m = 3.0;
  const MediumReturnModel model(params);
  for (const double s0 : {1.2, 2.0, 3.5, 20.0}) {
    const Segments layer{{s0, s0 + 4.0, 0.3}};
    const SoftReturn soft = model.Evaluate(layer, 40.0);
    const SoftReturn reference = model.Reference(layer, 40.0);
    ASSERT_GT(reference.strength, 0.0);
    EXPECT_NEAR(soft.strength, reference.strength, kGeneralStrength * reference.strength) << s0;
    EXPECT_NEAR(soft.range_m, reference.range_m, kGeneralRange) << s0;
  }
}

TEST(MediumReturnTest, StrengthBoundHoldsAndIsTightForAThinSheet) {
  // The bound of medium_return.h over the random profiles of the test
  // above, against Evaluate (which the sensor skips when the bound says the
  // return cannot be seen): never below it.
  std::mt19937 rng(3);
  const auto uniform = [&rng] { return static_cast<double>(rng()) / 4294967296.0; };
  for (int trial = 0; trial < 400; ++trial) {
    const int count = 1 + static_cast<int>(uniform() * 4.0);
    Segments profile;
    double s = uniform() < 0.3 ? 0.0 : 20.0 * uniform();
    double tau = 0.0;
    const double r0 = 1.0 + 99.0 * uniform();
    for (int k = 0; k < count; ++k) {
      const double length = 0.05 + 30.0 * uniform() * uniform();
      const double alpha = 0.005 * std::pow(1000.0, uniform());
      // Clipped to R0, as MediumState::Segments returns them.
      if (s < r0) {
        profile.push_back({s, std::min(s + length, r0), alpha});
        tau += alpha * (profile.back().s1 - profile.back().s0);
      }
      s += length + (uniform() < 0.5 ? 0.0 : 10.0 * uniform());
    }
    const double bound = Model().StrengthBound(profile, r0, std::exp(-2.0 * tau));
    EXPECT_GE(bound, Model().Evaluate(profile, r0).strength) << "trial " << trial;
  }
  // Thin sheets far out, where the bound is tightest, and dense layers
  // (up to 50 1/m, beyond the layer table) near the sensor.
  for (const double at : {1.0, 3.0, 30.0, 120.0, 290.0}) {
    for (const double alpha : {0.01, 1.0, 50.0}) {
      for (const double thickness : {0.001, 0.05, 2.0}) {
        const Segments layer{{at, at + thickness, alpha}};
        const double bound = Model().StrengthBound(layer, 300.0, std::exp(-2.0 * alpha * thickness));
        EXPECT_GE(bound, Model().Evaluate(layer, 300.0).strength) << at << " " << alpha << " " << thickness;
      }
    }
  }
  // A 1 cm sheet at 10 m of α = 1: strength π β (1 - e^{-0.02}) / (2α) /
  // 10.005² (ThinSheetReturnsItsIntegralAtItsOwnRange), the bound π β
  // (1 - e^{-0.02}) / (2α) / 10² with its 1 % margin: 1.011 times it.
  const Segments sheet{{10.0, 10.01, 1.0}};
  const double bound = Model().StrengthBound(sheet, 30.0, std::exp(-0.02));
  const double strength = Model().Evaluate(sheet, 30.0).strength;
  EXPECT_NEAR(bound / strength, 1.01 * 10.005 * 10.005 / 100.0, 1e-3);
  // Nothing before the overlap start, or behind the target, is bounded.
  EXPECT_EQ(Model().StrengthBound({{0.0, 0.85, 5.0}}, 30.0, std::exp(-8.5)), 0.0);
  EXPECT_EQ(Model().StrengthBound({{12.0, 14.0, 1.0}}, 11.0, 1.0), 0.0);
}

TEST(MediumReturnTest, ShorterPulseShortensTheWindow) {
  // τ_H = 10 ns: L = 2.998 m. A thin sheet still reads its own range and
  // its integral (the result does not depend on L; see the thin-sheet test).
  MediumReturnParams params;
  params.pulse_half_power_width_s = 10e-9;
  const MediumReturnModel model(params);
  const Segments sheet{{10.0, 10.01, 1.0}};
  const double expected =
      kPi * kBetaPerAlpha * (1.0 - std::exp(-0.02)) / 2.0 / (10.005 * 10.005);
  const SoftReturn soft = model.Evaluate(sheet, 50.0);
  EXPECT_NEAR(soft.strength, expected, 1e-4 * expected);
  EXPECT_NEAR(soft.range_m, 10.005, 0.005);
}

// ------------------------------------------------------------ (d) physics

TEST(MediumReturnTest, DenseSmokePeaksBetweenOneAndTwoMetres) {
  // α = 2/m: f ∝ ξ e^{-4r}/r² lives in [0.9, ~1.5] m, mean ≈ 1.1 m, so the
  // peak of the 6 m pulse response is at R* ≈ 1.1 + L/2 and reads ≈ 1.1 m
  // (a 5 cm quadrature by hand: R* = 4.10 m, range 1.10 m, strength 4.14e-4).
  const SoftReturn soft = Model().Evaluate({{0.0, 30.0, 2.0}}, 30.0);
  EXPECT_GT(soft.range_m, 1.0);
  EXPECT_LT(soft.range_m, 2.0);
  EXPECT_NEAR(soft.strength, 4.14e-4, 0.01 * 4.14e-4);
}

TEST(MediumReturnTest, NearWallInDenseSmokeReadsTheSmokesPeak) {
  // A wall 3 m away in smoke of α = 2/m. Under the old cap R <= R0 the
  // maximum sat on R = R0 = 3 m and read max(0, 3 - L/2) = 0, below any
  // minimum range. With echo positions up to R0 + L/2 it is the free peak,
  // R* ≈ 4.12 m (the medium the wall hides, r >= 3 m, lowers the peak by
  // 7e-6, Reference), reading ≈ 1.12 m. The free peak by brute force
  // (smoke to 8 m: its peak lies below 8 m, where the cut changes nothing),
  // good to 1e-6 and 1 mm; tolerances the table's and general path's.
  const SoftReturn free_peak = BruteForce({{0.0, 8.0, 2.0}}, 8.0);
  EXPECT_NEAR(free_peak.range_m, 1.12, 0.01);
  const SoftReturn table = Model().Evaluate({{0.0, 3.0, 2.0}}, 3.0);
  EXPECT_NEAR(table.range_m, free_peak.range_m, kTableRange);
  EXPECT_NEAR(table.strength, free_peak.strength, kTableStrength * free_peak.strength);
  const SoftReturn general = Model().Evaluate({{0.0, 1.5, 2.0}, {1.5, 3.0, 2.0}}, 3.0);
  EXPECT_NEAR(general.range_m, free_peak.range_m, kGeneralRange);
  EXPECT_NEAR(general.strength, free_peak.strength, kGeneralStrength * free_peak.strength);
}

TEST(MediumReturnTest, ReportedRangeLiesBetweenTheOverlapStartAndTheTarget) {
  // R* <= R0 + L/2 and P still rises below 0.9 m + L/2 (medium_return.h), so
  // the range read lies in [0.9 m, R0] on both paths, for every target from
  // just past the overlap start on.
  for (const double alpha : {0.001, 0.06, 0.5, 2.0, 10.0, 50.0}) {
    for (double r0 = 0.901; r0 < 12.0; r0 += 0.01) {
      for (const SoftReturn& soft :
           {Model().Evaluate({{0.0, r0, alpha}}, r0),
            Model().Evaluate({{0.0, 0.5 * r0, alpha}, {0.5 * r0, r0, alpha}}, r0)}) {
        ASSERT_GT(soft.strength, 0.0) << "alpha " << alpha << " R0 " << r0;
        EXPECT_LE(soft.range_m, r0) << "alpha " << alpha << " R0 " << r0;
        EXPECT_GE(soft.range_m, 0.9) << "alpha " << alpha << " R0 " << r0;
      }
    }
  }
}

TEST(MediumReturnTest, ThinFogHidesBehindANearTargetButBeatsAFarOne) {
  // ρ = 0.5 at normal incidence; hard strength ρ e^{-2αR0} / R0².
  // α = 0.01, R0 = 5 m: hard = 0.02 e^{-0.1} = 1.810e-2. Soft: T² ≈ 1, so
  // π β ∫ ξ/r² sin² ≈ π · 1.5355e-4 · 0.673 = 3.25e-4 (5 cm quadrature by
  // hand, peak at R* = 4.70 m): the target wins by 50×.
  const double hard_near = 0.5 * std::exp(-2.0 * 0.01 * 5.0) / 25.0;
  const SoftReturn near = Model().Evaluate({{0.0, 5.0, 0.01}}, 5.0);
  EXPECT_NEAR(near.strength, 3.25e-4, 0.01 * 3.25e-4);
  EXPECT_LT(near.strength, hard_near);
  // α = 0.06, R0 = 40 m: hard = 0.5 e^{-4.8} / 1600 = 2.572e-6; soft
  // ≈ π · 9.213e-4 · 0.572 = 1.656e-3: the fog wins by 600×.
  const double hard_far = 0.5 * std::exp(-2.0 * 0.06 * 40.0) / 1600.0;
  const SoftReturn far = Model().Evaluate({{0.0, 40.0, 0.06}}, 40.0);
  EXPECT_NEAR(far.strength, 1.656e-3, 0.01 * 1.656e-3);
  EXPECT_GT(far.strength, hard_far);
}

TEST(MediumReturnTest, ThinFogReturnGrowsWithAlpha) {
  // β ∝ α and T² ≈ 1 near the peak (e^{-2α·5 m} = 0.99 at α = 1e-3), so
  // doubling a thin fog's α doubles the soft strength within 1 %.
  const double s1 = Model().Evaluate({{0.0, 100.0, 1e-3}}, 100.0).strength;
  const double s2 = Model().Evaluate({{0.0, 100.0, 2e-3}}, 100.0).strength;
  EXPECT_NEAR(s2 / s1, 2.0, 0.02);
}

// ------------------------------------------------------------ (e) no medium

TEST(MediumReturnTest, NoMediumMeansNoSoftReturn) {
  const MediumReturnModel& model = Model();
  EXPECT_EQ(model.Evaluate({}, 50.0).strength, 0.0);
  EXPECT_EQ(model.Reference({}, 50.0).strength, 0.0);
  EXPECT_EQ(model.Evaluate({{0.0, 50.0, 0.0}}, 50.0).strength, 0.0);       // α = 0
  EXPECT_EQ(model.Evaluate({{5.0, 5.0, 1.0}}, 50.0).strength, 0.0);        // empty
  EXPECT_EQ(model.Evaluate({{0.0, 0.5, 5.0}}, 50.0).strength, 0.0);        // before overlap
  EXPECT_EQ(model.Evaluate({{60.0, 70.0, 1.0}}, 50.0).strength, 0.0);      // behind the target
  EXPECT_EQ(model.Evaluate({{0.0, 50.0, 0.1}}, 0.8).strength, 0.0);        // target in the gap
  EXPECT_EQ(model.Evaluate({{0.0, 50.0, 0.1}, {50, 60, 0}}, 0.8).strength, 0.0);
}

}  // namespace
}  // namespace gauntlet::sensors::lidar_internal
