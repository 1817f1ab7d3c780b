#include "gauntlet/core/rng.h"

#include <array>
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

namespace {

// Φ⁻¹(p) by Acklam's rational approximation (relative error < 1.2e-9).
double AcklamInverseNormalCdf(double p) {
  constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                          1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                          6.680131188771972e+01,  -1.328068155288572e+01};
  constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                          -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                          3.754408661907416e+00};
  constexpr double p_low = 0.02425;
  if (p < p_low || p > 1.0 - p_low) {
    const double q = std::sqrt(-2.0 * std::log(p < p_low ? p : 1.0 - p));
    const double x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
                     ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
    return p < p_low ? x : -x;
  }
  const double q = p - 0.5;
  const double r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// Φ⁻¹ tabulated on 1024 equal cells of (0, 1) for the hot loop (8 KiB: it
// stays in L1 next to the ray data): linear interpolation between nodes is
// within 2e-4 of Acklam's value for p in [1/64, 63/64] (|f''| <= 1400 there,
// cell 9.8e-4: f'' h² / 8 < 1.7e-4, in units of σ); beyond, where Φ⁻¹
// bends fast, Acklam's formula itself (3 % of draws).
constexpr int kNormalCells = 1024;
const std::array<double, kNormalCells + 1>& NormalTable() {
  static const std::array<double, kNormalCells + 1> table = [] {
    std::array<double, kNormalCells + 1> t{};
    for (int k = 1; k < kNormalCells; ++k) t[static_cast<std::size_t>(k)] = AcklamInverseNormalCdf(static_cast<double>(k) / kNormalCells);
    return t;  // the end nodes are never read
  }();
  return table;
}

double InverseNormalCdf(double p) {
  constexpr double lo = 1.0 / 64.0, hi = 63.0 / 64.0;
  if (p < lo || p > hi) return AcklamInverseNormalCdf(p);
  const double x = p * kNormalCells;
  const auto k = static_cast<std::size_t>(x);
  const double f = x - static_cast<double>(k);
  const auto& t = NormalTable();
  return t[k] + f * (t[k + 1] - t[k]);
}

}  // namespace

// Both deviates from one 64-bit value: its halves as uniforms in (0, 1)
// (midpoints of 2^32 cells, so tails reach 6.2σ), each through Φ⁻¹.
CounterRandom::Pair CounterRandom::NormalPair(std::uint64_t i) const {
  const std::uint64_t bits = U64(i);
  const double u1 = (static_cast<double>(bits >> 32) + 0.5) * 0x1.0p-32;
  const double u2 = (static_cast<double>(bits & 0xFFFFFFFFULL) + 0.5) * 0x1.0p-32;
  return {InverseNormalCdf(u1), InverseNormalCdf(u2)};
}

}  // namespace gauntlet
