// CounterRandom::NormalPairs eight lanes at a time with AVX-512 F and DQ
// (64-bit multiplies, 64-bit integer <-> double conversions, gathers).
//
// Bit-identical to the scalar NormalPair by construction: the hash is
// integer arithmetic; the halves' conversion to double, the +0.5, the
// scalings by 2^-32 and by the cell count and the cell's fraction are exact;
// the interpolation t0 + f (t1 - t0) is one subtraction, one multiplication
// and one addition, each correctly rounded as in the scalar code (the
// explicitly rounded intrinsics below can never be fused into an FMA); and
// the tails outside the table go through the same scalar Acklam function.
// Only functions carry the target attribute, so the rest of the library
// stays baseline x86-64 and the kernel runs only where CpuHasAvx512().
#include "gauntlet/core/rng.h"

#include <algorithm>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

namespace gauntlet::rng_detail {

#if defined(__x86_64__)

namespace {

constexpr int kRound = _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC;
// Pairs per chunk: the tail draws found in a chunk are set at its end.
constexpr std::size_t kChunk = 256;

// The draws outside the table, listed branch-free while a chunk is
// computed and then set by Acklam's formula in one predictable loop (a
// fifth of the vectors hold such a draw, so a branch per vector on them
// would be mispredicted often).
struct Tails {
  alignas(64) double p[2 * kChunk + 8];
  alignas(64) double* out[2 * kChunk + 8];
  std::size_t n = 0;
};

// Φ⁻¹ of eight uniforms in (0, 1) by the table's interpolation, stored
// into `out` in the `valid` lanes; the valid lanes outside [kTableLo,
// kTableHi] are also listed in `tails`, whose loop overwrites them.
__attribute__((target("avx512f,avx512dq"))) void InverseNormalCdf8(__m512d p, __mmask8 valid, const double* table,
                                                                 double* out, Tails& tails) {
  const __m512d x = _mm512_mul_round_pd(p, _mm512_set1_pd(kNormalCells), kRound);
  const __m512i k = _mm512_cvttpd_epu64(x);  // p < 1, so k <= kNormalCells - 1
  const __m512d f = _mm512_sub_round_pd(x, _mm512_cvtepu64_pd(k), kRound);
  const __m512d t0 = _mm512_i64gather_pd(k, table, 8);
  const __m512d t1 = _mm512_i64gather_pd(_mm512_add_epi64(k, _mm512_set1_epi64(1)), table, 8);
  const __m512d value =
      _mm512_add_round_pd(t0, _mm512_mul_round_pd(f, _mm512_sub_round_pd(t1, t0, kRound), kRound), kRound);
  _mm512_mask_storeu_pd(out, valid, value);
  const __mmask8 outside = valid & (_mm512_cmp_pd_mask(p, _mm512_set1_pd(kTableLo), _CMP_LT_OQ) |
                                    _mm512_cmp_pd_mask(p, _mm512_set1_pd(kTableHi), _CMP_GT_OQ));
  const __m512i where = _mm512_add_epi64(_mm512_set1_epi64(reinterpret_cast<long long>(out)),
                                         _mm512_set_epi64(56, 48, 40, 32, 24, 16, 8, 0));
  // Compressed in a register and stored whole (the list has a vector's
  // slack): a compressing store to memory is microcoded on some CPUs.
  _mm512_storeu_pd(tails.p + tails.n, _mm512_maskz_compress_pd(outside, p));
  _mm512_storeu_si512(tails.out + tails.n, _mm512_maskz_compress_epi64(outside, where));
  tails.n += static_cast<std::size_t>(__builtin_popcount(outside));
}

}  // namespace

__attribute__((target("avx512f,avx512dq"))) void NormalPairsAvx512(std::uint64_t key, const double* table,
                                                                   std::uint64_t first, std::uint64_t stride,
                                                                   std::size_t count, double* firsts,
                                                                   double* seconds) {
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  const __m512i lane = _mm512_set_epi64(7, 6, 5, 4, 3, 2, 1, 0);
  const __m512i golden = _mm512_set1_epi64(static_cast<long long>(kGolden));
  const __m512i mix1 = _mm512_set1_epi64(static_cast<long long>(0xBF58476D1CE4E5B9ULL));
  const __m512i mix2 = _mm512_set1_epi64(static_cast<long long>(0x94D049BB133111EBULL));
  const __m512i low32 = _mm512_set1_epi64(0xFFFFFFFFLL);
  const __m512d half = _mm512_set1_pd(0.5), cell = _mm512_set1_pd(0x1.0p-32);
  Tails tails;
  for (std::size_t chunk = 0; chunk < count; chunk += kChunk) {
    const std::size_t end = std::min(count, chunk + kChunk);
    tails.n = 0;
    for (std::size_t j = chunk; j < end; j += 8) {
      // The last lanes of a count that is not a multiple of 8 are computed
      // and not stored.
      const __mmask8 valid = end - j >= 8 ? __mmask8{0xFF} : static_cast<__mmask8>((1u << (end - j)) - 1u);
      // U64(i) = SplitMix64's finaliser of key + i·φ + φ, as CounterRandom::U64.
      const __m512i i = _mm512_add_epi64(_mm512_set1_epi64(static_cast<long long>(first + stride * j)),
                                         _mm512_mullo_epi64(lane, _mm512_set1_epi64(static_cast<long long>(stride))));
      __m512i z = _mm512_add_epi64(
          _mm512_add_epi64(_mm512_set1_epi64(static_cast<long long>(key)), _mm512_mullo_epi64(i, golden)), golden);
      z = _mm512_mullo_epi64(_mm512_xor_si512(z, _mm512_srli_epi64(z, 30)), mix1);
      z = _mm512_mullo_epi64(_mm512_xor_si512(z, _mm512_srli_epi64(z, 27)), mix2);
      z = _mm512_xor_si512(z, _mm512_srli_epi64(z, 31));
      // The halves as midpoints of 2^32 cells, as NormalPair.
      const __m512d u1 = _mm512_mul_round_pd(
          _mm512_add_round_pd(_mm512_cvtepu64_pd(_mm512_srli_epi64(z, 32)), half, kRound), cell, kRound);
      const __m512d u2 = _mm512_mul_round_pd(
          _mm512_add_round_pd(_mm512_cvtepu64_pd(_mm512_and_si512(z, low32)), half, kRound), cell, kRound);
      InverseNormalCdf8(u1, valid, table, firsts + j, tails);
      InverseNormalCdf8(u2, valid, table, seconds + j, tails);
    }
    for (std::size_t t = 0; t < tails.n; ++t) *tails.out[t] = AcklamInverseNormalCdf(tails.p[t]);
  }
}

#endif

}  // namespace gauntlet::rng_detail
