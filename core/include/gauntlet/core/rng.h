// Seeded random streams. Each noise stream has its own generator keyed by
// (seed, sensor name, stream name), so adding a sensor or a stream changes no
// other stream. The generator (xoshiro256**) and the normal deviate
// (Box-Muller) are implemented here, so outputs do not depend on the standard
// library's distribution implementations.
#pragma once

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
  // one hash.
  struct Pair {
    double first;
    double second;
  };
  Pair NormalPair(std::uint64_t i) const;

 private:
  std::uint64_t key_;
};

// 64-bit FNV-1a hash of a string, used to key streams by name.
std::uint64_t HashName(std::string_view text);

}  // namespace gauntlet
