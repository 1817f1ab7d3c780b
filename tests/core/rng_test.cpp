// Tests for core/src/rng.cpp
#include <cmath>
#include <cstring>
#include <cstdint>
#include <string_view>
#include <vector>

#include <gtest/gtest.h>

#include "gauntlet/core/cpu.h"
#include "gauntlet/core/rng.h"

namespace gauntlet {
namespace {

constexpr int kN = 100'000;

std::vector<double> Normals(RandomStream stream, int n) {
  std::vector<double> x(n);
  for (double& v : x) v = stream.Normal();
  return x;
}

// Pearson correlation of two equally long samples.
double Correlation(const std::vector<double>& x, const std::vector<double>& y) {
  const double n = static_cast<double>(x.size());
  double mx = 0.0, my = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= n;
  my /= n;
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
    syy += (y[i] - my) * (y[i] - my);
  }
  return sxy / std::sqrt(sxx * syy);
}

// ---------------------------------------------------------------- determinism

TEST(RngTest, SameKeyGivesSameSequence) {
  RandomStream a(42, "imu0", "gyro_white");
  RandomStream b(42, "imu0", "gyro_white");
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.NextU64(), b.NextU64()) << i;
  for (int i = 0; i < 1000; ++i) ASSERT_EQ(a.Normal(), b.Normal()) << i;
}

// A copy continues the same sequence independently, including a pending
// second Box-Muller deviate.
TEST(RngTest, CopyContinuesTheSequence) {
  RandomStream a(7, "lidar0", "range");
  a.Normal();  // leaves the spare deviate pending
  RandomStream b = a;
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.Normal(), b.Normal()) << i;
}

// ---------------------------------------------------------------- independence

// Streams that differ in one part of the key: the seed, the sensor, the
// stream, or sensor and stream swapped (the key must not be symmetric).
TEST(RngTest, DifferentKeysGiveIndependentStreams) {
  struct Key {
    std::uint64_t seed;
    std::string_view sensor, stream;
  };
  const Key base{42, "imu0", "gyro_white"};
  const std::vector<Key> others = {
      {43, "imu0", "gyro_white"},
      {42, "imu1", "gyro_white"},
      {42, "imu0", "accel_white"},
      {42, "gyro_white", "imu0"},
      {42, "", ""},
  };
  const std::vector<double> x = Normals(RandomStream(base.seed, base.sensor, base.stream), kN);
  RandomStream first_base(base.seed, base.sensor, base.stream);
  const std::uint64_t base_first = first_base.NextU64();
  for (const Key& k : others) {
    SCOPED_TRACE(testing::Message() << k.seed << " '" << k.sensor << "' '" << k.stream << "'");
    RandomStream s(k.seed, k.sensor, k.stream);
    EXPECT_NE(s.NextU64(), base_first);
    // The sample correlation of N independent normal pairs is ~N(0, 1/N):
    // within 4/√N except with probability 6e-5.
    const std::vector<double> y = Normals(RandomStream(k.seed, k.sensor, k.stream), kN);
    EXPECT_LT(std::abs(Correlation(x, y)), 4.0 / std::sqrt(kN));
  }
}

// ---------------------------------------------------------------- distributions

// N(0, 1): the sample mean has standard deviation 1/√N and the sample
// variance √(2/N) (fourth moment 3); each is allowed 4 of them.
TEST(RngTest, NormalHasUnitVariance) {
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    SCOPED_TRACE(seed);
    const std::vector<double> x = Normals(RandomStream(seed, "imu0", "accel_white"), kN);
    double sum = 0.0;
    for (const double v : x) sum += v;
    const double mean = sum / kN;
    double ss = 0.0;
    for (const double v : x) ss += (v - mean) * (v - mean);
    const double var = ss / (kN - 1);
    EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(kN));
    EXPECT_NEAR(var, 1.0, 4.0 * std::sqrt(2.0 / kN));
    // Consecutive deviates (the two halves of a Box-Muller pair, and the
    // pairs after one another) are uncorrelated: lag-1 correlation ~N(0, 1/N).
    const std::vector<double> head(x.begin(), x.end() - 1), tail(x.begin() + 1, x.end());
    EXPECT_LT(std::abs(Correlation(head, tail)), 4.0 / std::sqrt(kN));
  }
}

// U[0, 1): every value in range, mean ½ ± 4·√(1/12/N), variance 1/12 ± 4·√(1/180/N)
// (the variance of the sample variance of U[0,1) is (1/80 − 1/144)/N = 1/(180 N)).
TEST(RngTest, UniformIsInUnitInterval) {
  RandomStream s(9, "cam0", "shot");
  double sum = 0.0, sum_sq = 0.0;
  for (int i = 0; i < kN; ++i) {
    const double u = s.Uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum_sq += u * u;
  }
  const double mean = sum / kN;
  const double var = sum_sq / kN - mean * mean;
  EXPECT_NEAR(mean, 0.5, 4.0 * std::sqrt(1.0 / 12.0 / kN));
  EXPECT_NEAR(var, 1.0 / 12.0, 4.0 * std::sqrt(1.0 / 180.0 / kN));

  for (int i = 0; i < 1000; ++i) {
    const double u = s.Uniform(-2.0, 3.0);
    ASSERT_GE(u, -2.0);
    ASSERT_LT(u, 3.0);
  }
}

// ---------------------------------------------------------------- HashName

// 64-bit FNV-1a: h = 0xcbf29ce484222325; for each byte h = (h ^ byte) · 0x100000001b3
// mod 2⁶⁴. The empty string is the offset basis. For "a" (0x61):
// h ^ 0x61 = 0xcbf29ce484222344; with 0x100000001b3 = 2⁴⁰ + 0x1b3,
// h · 2⁴⁰ mod 2⁶⁴ = 0x222344 << 40 = 0x2223440000000000 and
// h · 0x1b3 mod 2⁶⁴ = 0x8d40984c8601ec8c, whose sum mod 2⁶⁴ is
// 0xaf63dc4c8601ec8c. "foobar" → 0x85944171f73967e8 is a published FNV test
// vector.
TEST(RngTest, HashNameIsFnv1a) {
  EXPECT_EQ(HashName(""), 0xcbf29ce484222325ULL);
  EXPECT_EQ(HashName("a"), 0xaf63dc4c8601ec8cULL);
  EXPECT_EQ(HashName("foobar"), 0x85944171f73967e8ULL);
  EXPECT_NE(HashName("imu0"), HashName("imu1"));
}

}  // namespace
}  // namespace gauntlet

// ------------------------------------------------------------ counter-based

namespace gauntlet {
namespace {

// Value i depends on (key, i) only: any evaluation order gives the same values.
TEST(CounterRandomTest, ValueDependsOnlyOnKeyAndIndex) {
  const CounterRandom a(7, "lidar0", "range"), b(7, "lidar0", "range");
  EXPECT_EQ(a.U64(123456), b.U64(123456));
  const double forward = a.Normal(99);
  for (std::uint64_t i = 0; i < 99; ++i) (void)a.Normal(i);
  EXPECT_EQ(a.Normal(99), forward);
  EXPECT_NE(CounterRandom(7, "lidar1", "range").U64(5), a.U64(5));
  EXPECT_NE(CounterRandom(8, "lidar0", "range").U64(5), a.U64(5));
  EXPECT_NE(CounterRandom(7, "lidar0", "detect").U64(5), a.U64(5));
  EXPECT_EQ(a.NormalPair(42).first, a.Normal(42));
}

// N(0, 1) over consecutive indices: mean 0 ± 4/√N, variance 1 ± 4√(2/N),
// tail fractions, lag-1 correlation ~N(0, 1/N); uniforms in [0, 1) with
// mean ½ ± 4√(1/12/N).
TEST(CounterRandomTest, MomentsOverConsecutiveIndices) {
  const CounterRandom r(3, "lidar0", "range");
  std::vector<double> x(kN);
  double sum = 0.0, usum = 0.0;
  for (int i = 0; i < kN; ++i) {
    // Both halves of the pairs, interleaved: lag-1 checks their independence.
    const CounterRandom::Pair pair = r.NormalPair(static_cast<std::uint64_t>(i / 2));
    x[i] = i % 2 == 0 ? pair.first : pair.second;
    sum += x[i];
    const double u = r.Uniform(static_cast<std::uint64_t>(i));
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    usum += u;
  }
  const double mean = sum / kN;
  double ss = 0.0;
  int beyond_2 = 0, beyond_3 = 0;
  for (const double v : x) {
    ss += (v - mean) * (v - mean);
    beyond_2 += std::abs(v) > 2.0;
    beyond_3 += std::abs(v) > 3.0;
  }
  EXPECT_NEAR(mean, 0.0, 4.0 / std::sqrt(kN));
  EXPECT_NEAR(ss / (kN - 1), 1.0, 4.0 * std::sqrt(2.0 / kN));
  // Tails: P(|z| > 2) = 0.0455, P(|z| > 3) = 0.0027 (binomial, 4σ).
  EXPECT_NEAR(beyond_2 / static_cast<double>(kN), 0.0455, 4.0 * std::sqrt(0.0455 * 0.9545 / kN));
  EXPECT_NEAR(beyond_3 / static_cast<double>(kN), 0.0027, 4.0 * std::sqrt(0.0027 * 0.9973 / kN));
  EXPECT_NEAR(usum / kN, 0.5, 4.0 * std::sqrt(1.0 / 12.0 / kN));
  const std::vector<double> head(x.begin(), x.end() - 1), tail(x.begin() + 1, x.end());
  EXPECT_LT(std::abs(Correlation(head, tail)), 4.0 / std::sqrt(kN));
}

// The tabulated Φ⁻¹ against Acklam's formula, draw by draw, over 4 million
// draws: within the table's interpolation bound in the centre, 2e-4 σ
// (f'' h² / 8 < 1.7e-4; rng.h), and the formula itself in the tails (3.1 %
// of the draws, beyond 1/64 and 63/64).
TEST(CounterRandomTest, TabulatedInverseCdfFollowsAcklam) {
  const CounterRandom r(11, "camera0", "pixel");
  double worst_centre = 0.0, worst_tail = 0.0;
  int in_tail = 0;
  for (std::uint64_t i = 0; i < 2'000'000; ++i) {
    const std::uint64_t bits = r.U64(i);
    const CounterRandom::Pair pair = r.NormalPair(i);
    const std::pair<std::uint64_t, double> halves[] = {{bits >> 32, pair.first}, {bits & 0xFFFFFFFFULL, pair.second}};
    for (const auto& [half, z] : halves) {
      const double p = (static_cast<double>(half) + 0.5) * 0x1.0p-32;
      const double error = std::abs(z - rng_detail::AcklamInverseNormalCdf(p));
      const bool tail = p < 1.0 / 64.0 || p > 63.0 / 64.0;
      in_tail += tail;
      (tail ? worst_tail : worst_centre) = std::max(tail ? worst_tail : worst_centre, error);
    }
  }
  EXPECT_LT(worst_centre, 2e-4);
  EXPECT_EQ(worst_tail, 0.0);
  // P(p in a tail) = 2/64 (binomial, 4σ): the tail branch is exercised.
  EXPECT_NEAR(in_tail / 4e6, 2.0 / 64.0, 4.0 * std::sqrt(2.0 / 64.0 / 4e6));
}

// NormalPairs is NormalPair lane by lane, bit for bit, on both paths: the
// scalar one, and the one NormalPairs takes (the AVX-512 kernel on a CPU
// that has it, as this project's machines do). Counts of 0, 1, a
// partial vector, a chunk and one draw more (256 draws a chunk), and a
// count of 100,000 that reaches both tails thousands of times; strides 1,
// 2 and an odd large one, and a start near 2^64 whose indices wrap.
TEST(CounterRandomTest, BatchedPairsAreTheSingleDraws) {
  const CounterRandom r(5, "lidar0", "return_noise");
  struct Case {
    std::uint64_t first, stride;
    std::size_t count;
  };
  const Case cases[] = {{0, 1, 0},      {3, 2, 1},     {10, 2, 7},        {1000, 1, 256},
                        {77, 2, 257},   {5, 1, 100'000}, {1ULL << 40, 12345, 4099}, {~0ULL - 900, 1, 2000}};
  const auto check = [&](const char* path, const auto& draw) {
    for (const Case& c : cases) {
      std::vector<double> firsts(c.count + 1, -99.0), seconds(c.count + 1, -99.0);
      draw(c, firsts.data(), seconds.data());
      int mismatches = 0;
      for (std::size_t j = 0; j < c.count; ++j) {
        const CounterRandom::Pair want = r.NormalPair(c.first + c.stride * j);
        mismatches += std::memcmp(&want.first, &firsts[j], sizeof(double)) != 0 ||
                      std::memcmp(&want.second, &seconds[j], sizeof(double)) != 0;
      }
      EXPECT_EQ(mismatches, 0) << path << ": first " << c.first << ", stride " << c.stride << ", count " << c.count;
      // Nothing is written past the count.
      EXPECT_EQ(firsts[c.count], -99.0) << path << ", count " << c.count;
      EXPECT_EQ(seconds[c.count], -99.0) << path << ", count " << c.count;
    }
  };
  check("NormalPairs", [&](const Case& c, double* f, double* s) { r.NormalPairs(c.first, c.stride, c.count, f, s); });
  check("scalar", [&](const Case& c, double* f, double* s) {
    rng_detail::NormalPairsScalar(r, c.first, c.stride, c.count, f, s);
  });
  // Where this CPU has AVX-512, NormalPairs above ran its kernel.
  RecordProperty("path", CpuHasAvx512() ? "avx512" : "scalar");
}

}  // namespace
}  // namespace gauntlet
