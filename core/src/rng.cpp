#include "gauntlet/core/rng.h"

#include <cmath>
#include <numbers>

namespace gauntlet {
namespace {

std::uint64_t SplitMix64(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9E3779B97F4A7C15ULL);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::uint64_t Rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

}  // namespace

std::uint64_t HashName(std::string_view text) {
  std::uint64_t h = 0xCBF29CE484222325ULL;
  for (const char c : text) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001B3ULL;
  }
  return h;
}

RandomStream::RandomStream(std::uint64_t seed, std::string_view sensor, std::string_view stream) {
  std::uint64_t x = seed ^ Rotl(HashName(sensor), 17) ^ Rotl(HashName(stream), 41);
  for (auto& s : s_) s = SplitMix64(x);
}

std::uint64_t RandomStream::NextU64() {
  // xoshiro256** (Blackman and Vigna, 2018).
  const std::uint64_t result = Rotl(s_[1] * 5, 7) * 9;
  const std::uint64_t t = s_[1] << 17;
  s_[2] ^= s_[0];
  s_[3] ^= s_[1];
  s_[1] ^= s_[2];
  s_[0] ^= s_[3];
  s_[2] ^= t;
  s_[3] = Rotl(s_[3], 45);
  return result;
}

double RandomStream::Uniform() { return static_cast<double>(NextU64() >> 11) * 0x1.0p-53; }

double RandomStream::Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

double RandomStream::Normal() {
  if (has_spare_) {
    has_spare_ = false;
    return spare_normal_;
  }
  // Box-Muller on (0, 1] to avoid log(0).
  const double u1 = 1.0 - Uniform();
  const double u2 = Uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * std::numbers::pi * u2;
  spare_normal_ = r * std::sin(phi);
  has_spare_ = true;
  return r * std::cos(phi);
}

CounterRandom::CounterRandom(std::uint64_t seed, std::string_view sensor, std::string_view stream) {
  std::uint64_t x = seed ^ Rotl(HashName(sensor), 17) ^ Rotl(HashName(stream), 41);
  key_ = SplitMix64(x);
}

std::uint64_t CounterRandom::U64(std::uint64_t i) const {
  std::uint64_t x = key_ + i * 0x9E3779B97F4A7C15ULL;
  return SplitMix64(x);
}

double CounterRandom::Uniform(std::uint64_t i) const {
  return static_cast<double>(U64(i) >> 11) * 0x1.0p-53;
}

double CounterRandom::Normal(std::uint64_t i) const { return NormalPair(i).first; }

CounterRandom::Pair CounterRandom::NormalPair(std::uint64_t i) const {
  const double u1 = 1.0 - Uniform(2 * i);  // (0, 1]: no log(0)
  const double u2 = Uniform(2 * i + 1);
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * std::numbers::pi * u2;
  return {r * std::cos(phi), r * std::sin(phi)};
}

}  // namespace gauntlet
