#include "gauntlet/core/rng.h"

#include <array>
#include <cmath>
#include <numbers>

#include "gauntlet/core/cpu.h"

namespace gauntlet {
namespace {

using rng_detail::SplitMix64;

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

CounterRandom::CounterRandom(std::uint64_t seed, std::string_view sensor, std::string_view stream)
    : table_(rng_detail::NormalTable()) {
  std::uint64_t x = seed ^ Rotl(HashName(sensor), 17) ^ Rotl(HashName(stream), 41);
  key_ = SplitMix64(x);
}

void CounterRandom::NormalPairs(std::uint64_t first, std::uint64_t stride, std::size_t count, double* firsts,
                                double* seconds) const {
#if defined(__x86_64__)
  if (CpuHasAvx512()) {
    rng_detail::NormalPairsAvx512(key_, table_, first, stride, count, firsts, seconds);
    return;
  }
#endif
  rng_detail::NormalPairsScalar(*this, first, stride, count, firsts, seconds);
}

namespace rng_detail {

void NormalPairsScalar(const CounterRandom& random, std::uint64_t first, std::uint64_t stride,
                       std::size_t count, double* firsts, double* seconds) {
  for (std::size_t j = 0; j < count; ++j) {
    const CounterRandom::Pair pair = random.NormalPair(first + stride * j);
    firsts[j] = pair.first;
    seconds[j] = pair.second;
  }
}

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

// The nodes of the inverse CDF's table (8 KiB: it stays in L1 next to the
// ray or pixel data), built once.
const double* NormalTable() {
  static const std::array<double, kNormalCells + 1> table = [] {
    std::array<double, kNormalCells + 1> t{};
    for (int k = 1; k < kNormalCells; ++k) t[static_cast<std::size_t>(k)] = AcklamInverseNormalCdf(static_cast<double>(k) / kNormalCells);
    return t;  // the end nodes are never read
  }();
  return table.data();
}

}  // namespace rng_detail

}  // namespace gauntlet
