// Seeded random streams. Each noise stream has its own generator keyed by
// (seed, sensor name, stream name), so adding a sensor or a stream changes no
// other stream. The generator (xoshiro256**) and the normal deviate
// (Box-Muller) are implemented here, so outputs do not depend on the standard
// library's distribution implementations.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>

namespace gauntlet {

class RandomStream {
 public:
  // Copyable: a copy continues the same sequence independently.
  RandomStream(std::uint64_t seed, std::string_view sensor, std::string_view stream);

  // Uniform 64-bit integer.
  std::uint64_t NextU64();
  // Uniform double in [0, 1).
  double Uniform();
  // Uniform double in [lo, hi).
  double Uniform(double lo, double hi);
  // Standard normal deviate N(0, 1).
  double Normal();

 private:
  std::uint64_t s_[4];
  double spare_normal_ = 0.0;
  bool has_spare_ = false;
};

// Counter-based random numbers for data-parallel sensors (one value per ray):
// value i is a pure function of (key, i), so results do not depend on which
// thread computes which ray or in what order. The key is derived from (seed,
// sensor, stream) as for RandomStream; the mix is SplitMix64's finaliser of
// key + i·φ (Steele et al., 2014), which passes BigCrush for consecutive i.
class CounterRandom {
 public:
  CounterRandom(std::uint64_t seed, std::string_view sensor, std::string_view stream);

  // Uniform 64-bit integer number i.
  std::uint64_t U64(std::uint64_t i) const;
  // Uniform double in [0, 1) number i.
  double Uniform(std::uint64_t i) const;
  // Standard normal deviate number i (NormalPair(i).first).
  double Normal(std::uint64_t i) const;
  // Two independent standard normal deviates number i: the two 32-bit halves
  // of U64(i) as uniforms, each through the inverse normal CDF (Acklam's
  // approximation, relative error < 1.2e-9, tabulated to within 2e-4 σ
  // for the central 97 %), for hot loops that need two per item at the cost of
  // one hash. Inline: a ray's or a pixel's noise is drawn in the hot loop.
  struct Pair {
    double first;
    double second;
  };
  Pair NormalPair(std::uint64_t i) const;
  // NormalPair(first + stride·j) for j in [0, count): its deviates into
  // firsts[j] and seconds[j], the same bits as NormalPair lane by lane.
  // Eight lanes at a time where the CPU has AVX-512 (chosen at run time),
  // for the hot loops that draw a batch at once (a LiDAR block's rays, a
  // camera's pixels).
  void NormalPairs(std::uint64_t first, std::uint64_t stride, std::size_t count, double* firsts,
                   double* seconds) const;

 private:
  double InverseNormalCdf(double p) const;

  std::uint64_t key_;
  const double* table_;  // rng_detail::NormalTable()
};

namespace rng_detail {

// Φ⁻¹ on kNormalCells equal cells of (0, 1): the node values, kNormalCells
// + 1 of them (the end nodes are never read).
inline constexpr int kNormalCells = 1024;
// The table serves p in [kTableLo, kTableHi]; Acklam's formula the rest.
inline constexpr double kTableLo = 1.0 / 64.0, kTableHi = 63.0 / 64.0;
const double* NormalTable();
// Φ⁻¹(p) by Acklam's rational approximation (relative error < 1.2e-9).
double AcklamInverseNormalCdf(double p);

// The two implementations behind CounterRandom::NormalPairs, for tests that
// hold them to each other. The AVX-512 one exists on x86-64 only and may be
// called only where CpuHasAvx512() (gauntlet/core/cpu.h).
void NormalPairsScalar(const CounterRandom& random, std::uint64_t first, std::uint64_t stride,
                       std::size_t count, double* firsts, double* seconds);
#if defined(__x86_64__)
void NormalPairsAvx512(std::uint64_t key, const double* table, std::uint64_t first, std::uint64_t stride,
                       std::size_t count, double* firsts, double* seconds);
#endif

inline std::uint64_t SplitMix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace rng_detail

inline std::uint64_t CounterRandom::U64(std::uint64_t i) const {
  std::uint64_t x = key_ + i * 0x9E3779B97F4A7C15ULL;
  return rng_detail::SplitMix64(x);
}

inline double CounterRandom::Uniform(std::uint64_t i) const {
  return static_cast<double>(U64(i) >> 11) * 0x1.0p-53;
}

// The table for p in [1/64, 63/64]: linear interpolation between nodes is
// within 2e-4 of Acklam's value there (|f''| <= 1400, cell 9.8e-4: f'' h² / 8
// < 1.7e-4, in units of σ); beyond, where Φ⁻¹ bends fast, Acklam's formula
// itself (3 % of draws).
inline double CounterRandom::InverseNormalCdf(double p) const {
  if (p < rng_detail::kTableLo || p > rng_detail::kTableHi) [[unlikely]] return rng_detail::AcklamInverseNormalCdf(p);
  const double x = p * rng_detail::kNormalCells;
  const auto k = static_cast<std::size_t>(x);
  const double f = x - static_cast<double>(k);
  return table_[k] + f * (table_[k + 1] - table_[k]);
}

// Both deviates from one 64-bit value: its halves as uniforms in (0, 1)
// (midpoints of 2^32 cells, so tails reach 6.2σ), each through Φ⁻¹.
inline CounterRandom::Pair CounterRandom::NormalPair(std::uint64_t i) const {
  const std::uint64_t bits = U64(i);
  const double u1 = (static_cast<double>(bits >> 32) + 0.5) * 0x1.0p-32;
  const double u2 = (static_cast<double>(bits & 0xFFFFFFFFULL) + 0.5) * 0x1.0p-32;
  return {InverseNormalCdf(u1), InverseNormalCdf(u2)};
}

inline double CounterRandom::Normal(std::uint64_t i) const { return NormalPair(i).first; }

// 64-bit FNV-1a hash of a string, used to key streams by name.
std::uint64_t HashName(std::string_view text);

}  // namespace gauntlet
