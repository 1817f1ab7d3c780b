// Soft returns of a LiDAR pulse from an airborne medium, after Hahner et al.,
// ICCV 2021 (DESIGN §3). See medium_return.h for the model and its units.
//
// With L = c τ_H, ω = 2π / L and f(r) = β(r) ξ(r) T²(r) / r² for r <= R0
// (0 beyond: the medium is cut at the hard target), the soft return
//   P(R) = ∫_{R-L}^{R} f(r) sin²(π (R - r) / L) dr
// becomes, by sin²(x) = (1 - cos 2x) / 2 and cos ω(R - r) = Re e^{iωR} e^{-iωr},
//   P(R) = ½ [ ∫_{R-L}^{R} f dr - Re( e^{iωR} ∫_{R-L}^{R} f e^{-iωr} dr ) ].      (1)
// On a grid of step h = L / n both window integrals are running sums of n
// cell integrals, so every grid node's P costs O(1) (Sweep below). In a piece
// of a cell inside one segment, from x to x + d, f = β T²(x) e^{-2αu} g(x+u)
// with g = ξ/r². g is expanded to second order about the piece's midpoint,
// g ≈ g + g' v + ½ g'' v² (v = u - d/2; a constant g errs by g'/g · h, 25 %
// where the kernel or e^{-2αu} weights one end of a cell, and a linear one by
// g''h²/8g, 2 % across the overlap ramp), while the exponential and the
// phasor are integrated exactly. With s = 2α (the ∫f part) or s = 2α + iω
// (the phasor part) and E = e^{-sd}, the moments
//   A_n = ∫_0^d v^n e^{-su} du:
//   A0 = (1 - E)/s,
//   A1 = (1 - E)/s² - d (1 + E)/(2s),
//   A2 = d² (1 - E)/(4s) - d (1 + E)/s² + 2 (1 - E)/s³,                     (2)
// give ∫ piece = β T²(x) [g A0 + g' A1 + ½ g'' A2] (times e^{-iωx} for the
// phasor part). Between cells T² and the phasor advance by constant factors
// and a full cell's moments are constants of its segment, so a full cell
// costs no exp or cos; only cells cut by a segment edge or the overlap knee
// evaluate (2) afresh.
#include "medium_return.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <numbers>
#include <vector>

namespace gauntlet::sensors::lidar_internal {
namespace {

constexpr double kSpeedOfLight = 299'792'458.0;  // m/s
constexpr double kLn20 = 2.99573227355399099;    // MOR = ln 20 / α
constexpr double kPi = std::numbers::pi;

// General path: cells of about 0.2 m, a whole number n of them per pulse
// length (L / 30 for τ_H = 20 ns). With the second-order cell integrals of
// Eq. (2) the error against Reference for fogs from the sensor split in two
// segments (α 0.005 .. 5 1/m, R0 1 .. 150 m) was 6e-5 (strength, relative)
// and 1 mm (range) at 0.05 m cells and 5e-4 and 1.5 mm at 0.2 m, where a ray
// costs a quarter as much. P between nodes is found by a parabola (P is
// smooth on the scale L / 2π ≈ 1 m); over 3000 random profiles of 1-4
// segments (α 0.005 .. 5 1/m, R0 1 .. 100 m, as in lidar_medium_return_test)
// the worst was 2.5e-4 and 6.4 mm, at flat maxima on a kink of P'' (a
// segment edge crossing the window's end); over fogs from the sensor split in
// two, R0 0.92 .. 150 m, 2.7e-4 and 0.9 mm.
constexpr double kGridStep = 0.2;  // m
constexpr int kMaxWindowCells = 256;
// Pieces on the overlap ramp are at most this long (g = ξ/r² curves most
// there; 0.1 m pieces erred by 0.6 % at R0 < 1.5 m).
constexpr double kRampPieceMax = 0.05;  // m
// Longest grid of the general path (410 m at 0.2 m); the early stop ends
// every realistic ray long before.
constexpr int kMaxCells = 2048;
// The early-stop bound is checked every few cells (it costs a division);
// a power of 2.
constexpr int kStopCheckCells = 4;
// Segments whose suffix maxima of β the general path keeps on the stack.
constexpr int kMaxSuffixSegments = 64;

// The homogeneous table: rows log-spaced in α, columns log-spaced in
// δ = R0 - overlap_start (the cut maximum grows like δ² near the overlap
// start, so its ln is nearly linear in ln δ there). Sizes chosen from the
// measured interpolation error (see Evaluate): 96 columns gave 0.11 %, 192
// give 0.085 %, the rest being the step in α (two tables of 98 KB of
// floats, ln J and R*).
constexpr double kTableAlphaMin = 1e-4;  // 1/m; below, J is flat in α
constexpr double kTableAlphaMax = 50.0;  // 1/m (MOR 6 cm)
constexpr int kTableRows = 128;
constexpr int kTableColumns = 192;
constexpr double kTableDepthMin = 0.01;  // m: δ below it, a sheet (see Evaluate)
// The last column lies this far beyond the largest peak found on the
// general grid (whose error is ~1 mm).
constexpr double kTableDepthMargin = 0.02;  // m
// The table's rows are integrated on a fine grid (L / 1200 ≈ 5 mm).
constexpr int kTableWindowCells = 1200;
constexpr double kTableRangeMax = 300.0;  // m: rows integrate at most this far

// A complex number for the hot loop (std::complex multiplication guards
// against NaN/∞ through a library call). Trivial, so the ring buffers below
// cost nothing to declare; initialise with {} where a value is needed.
struct Phasor {
  double re;
  double im;
};
inline Phasor Mul(const Phasor& a, const Phasor& b) {
  return {a.re * b.re - a.im * b.im, a.re * b.im + a.im * b.re};
}
inline Phasor Scale(double s, const Phasor& a) { return {s * a.re, s * a.im}; }

// What the integrand needs of the parameters.
struct Pulse {
  double length_m;             // L = c τ_H
  double omega;                // ω = 2π / L, rad/m
  double overlap_start_m;      // ξ = 0 below
  double overlap_full_m;       // ξ = 1 above
  double beta_per_alpha;       // β / α = backscatter_coefficient / ln 20 (1/sr)
};

Pulse MakePulse(const MediumReturnParams& p) {
  const double length = kSpeedOfLight * p.pulse_half_power_width_s;
  return {length, 2.0 * kPi / length, p.overlap_start_m, p.overlap_full_m,
          p.backscatter_coefficient / kLn20};
}

// Overlap ξ(r): 0 below the start, linear to 1 at full overlap.
inline double Overlap(const Pulse& pulse, double r) {
  if (r <= pulse.overlap_start_m) return 0.0;
  if (r >= pulse.overlap_full_m) return 1.0;
  return (r - pulse.overlap_start_m) / (pulse.overlap_full_m - pulse.overlap_start_m);
}

// dξ/dr, 1/m.
inline double OverlapSlope(const Pulse& pulse, double r) {
  if (r <= pulse.overlap_start_m || r >= pulse.overlap_full_m) return 0.0;
  return 1.0 / (pulse.overlap_full_m - pulse.overlap_start_m);
}

// The moments of Eq. (2) over a piece of length d in a segment of α (the
// ½ of the quadratic term folded into m2 and z2).
struct PieceMoments {
  double m0, m1, m2;  // ∫ v^n e^{-2αu} du, m^(n+1)
  Phasor z0, z1, z2;  // ∫ v^n e^{-(2α+iω)u} du
  double decay;       // e^{-2αd}
  Phasor turn;        // e^{-iωd}, the phasor's advance over the piece
};

// e^{-iθ}.
inline Phasor Turn(double angle) { return {std::cos(angle), -std::sin(angle)}; }

// `turn`, when given, is Turn(omega * d) already computed.
PieceMoments MomentsOf(double alpha, double omega, double d, const Phasor* turn = nullptr) {
  PieceMoments m{};
  const double x = 2.0 * alpha * d;
  const double em = std::expm1(-x);
  m.decay = 1.0 + em;
  if (x < 1e-3) {
    // Series in x = sd: the closed forms cancel as αd -> 0. A0 is kept to
    // x³ (relative error x⁴/120 < 1e-14); A1 and A2 only correct g' and g''
    // terms, so x² is plenty.
    m.m0 = d * (1.0 + x * (-0.5 + x * (1.0 / 6.0 - x / 24.0)));
    m.m1 = -x * d * d / 12.0 * (1.0 - 0.5 * x);
    m.m2 = 0.5 * d * d * d / 12.0 * (1.0 - 0.5 * x);
  } else {
    const double inv_s = 1.0 / (2.0 * alpha);
    const double one_minus = -em, one_plus = 2.0 + em;
    m.m0 = one_minus * inv_s;
    m.m1 = one_minus * inv_s * inv_s - 0.5 * d * one_plus * inv_s;
    m.m2 = 0.5 * (0.25 * d * d * one_minus * inv_s - d * one_plus * inv_s * inv_s +
                  2.0 * one_minus * inv_s * inv_s * inv_s);
  }
  // s = 2α + iω, 1/s = (2α - iω)/|s|². For a short piece A1 and A2 lose
  // relative accuracy to cancellation, but their absolute error stays
  // ~ε/|s|³ (1e-16 m³), far below any piece that matters.
  m.turn = turn != nullptr ? *turn : Turn(omega * d);
  const Phasor e{m.decay * m.turn.re, m.decay * m.turn.im};  // E
  const double norm = 4.0 * alpha * alpha + omega * omega;
  const Phasor inv_s{2.0 * alpha / norm, -omega / norm};
  const Phasor one_minus{1.0 - e.re, -e.im};
  const Phasor one_plus{1.0 + e.re, e.im};
  const Phasor a0 = Mul(one_minus, inv_s);
  const Phasor a0_s = Mul(a0, inv_s);       // (1 - E)/s²
  const Phasor b = Mul(one_plus, inv_s);    // (1 + E)/s
  const Phasor b_s = Mul(b, inv_s);         // (1 + E)/s²
  const Phasor a0_s2 = Mul(a0_s, inv_s);    // (1 - E)/s³
  m.z0 = a0;
  m.z1 = {a0_s.re - 0.5 * d * b.re, a0_s.im - 0.5 * d * b.im};
  m.z2 = {0.5 * (0.25 * d * d * a0.re - d * b_s.re + 2.0 * a0_s2.re),
          0.5 * (0.25 * d * d * a0.im - d * b_s.im + 2.0 * a0_s2.im)};
  return m;
}

// One piece's share of the window integrals of Eq. (1), by Eq. (2):
// β T²(x) [g A0 + g' A1 + ½ g'' A2] about the piece's midpoint m (g = ξ q,
// q = 1/r², ξ'' = 0), and its phasor part times `at` = e^{-iω(x - origin)},
// x the piece's start. beta_t2 = β T²(x).
struct PieceIntegral {
  double mass;    // ∫ f dr, 1/m²
  Phasor phased;  // ∫ f e^{-iω(r - origin)} dr, 1/m²
};
inline PieceIntegral IntegratePiece(const Pulse& pulse, double beta_t2, double m,
                                    const PieceMoments& moments, const Phasor& at) {
  const double inv_m = 1.0 / m;
  const double q = inv_m * inv_m;
  const double dq = -2.0 * q * inv_m;
  const double d2q = 6.0 * q * inv_m * inv_m;
  const double xi = Overlap(pulse, m);
  const double dxi = OverlapSlope(pulse, m);
  const double g = xi * q;
  const double dg = dxi * q + xi * dq;
  const double d2g = 2.0 * dxi * dq + xi * d2q;
  const Phasor z{g * moments.z0.re + dg * moments.z1.re + d2g * moments.z2.re,
                 g * moments.z0.im + dg * moments.z1.im + d2g * moments.z2.im};
  return {beta_t2 * (g * moments.m0 + dg * moments.m1 + d2g * moments.m2),
          Scale(beta_t2, Mul(at, z))};
}

// A piece past the overlap ramp (ξ = 1) needs only A0, A1 and (3/2) A2:
// with g = q = 1/m², g' = -2q/m and g'' = 6q/m² about the midpoint m,
// g A0 + g' A1 + ½ g'' A2 = q [A0 - 2 (A1 - (3/2) A2 / m) / m].
struct FarField {
  double m0, m1, m2_3;
  Phasor z0, z1, z2_3;
};
FarField FarFieldOf(const PieceMoments& m) {
  return {m.m0, m.m1, 3.0 * m.m2, m.z0, m.z1, {3.0 * m.z2.re, 3.0 * m.z2.im}};
}
// IntegratePiece for such a piece about `mid`, β T²(x) = beta · t2.
inline PieceIntegral FarFieldPiece(double beta, double t2, double mid, const FarField& f,
                                   const Phasor& at) {
  const double inv_m = 1.0 / mid;
  const double wq = beta * t2 * inv_m * inv_m;
  const Phasor gz{f.z0.re - 2.0 * inv_m * (f.z1.re - inv_m * f.z2_3.re),
                  f.z0.im - 2.0 * inv_m * (f.z1.im - inv_m * f.z2_3.im)};
  return {wq * (f.m0 - 2.0 * inv_m * (f.m1 - inv_m * f.m2_3)), Scale(wq, Mul(at, gz))};
}

// n cells of step L / n per pulse length, and the phasors e^{-iω j h}.
struct Grid {
  int cells_per_pulse = 0;
  double step_m = 0.0;
  std::vector<Phasor> phase;  // j = 0 .. n-1
  Phasor cell_turn{};         // e^{-iωh}, a full cell's turn
};

// The moments of a full cell of a segment of α on `grid`. Neighbouring rays
// cross the same volumes, so the last α a thread asked for is kept (keyed by
// value: the same bits as computing them afresh).
const PieceMoments& FullCellMoments(const Pulse& pulse, const Grid& grid, double alpha) {
  struct Cached {
    double alpha = -1.0, omega = 0.0, step_m = 0.0;
    PieceMoments moments{};
  };
  thread_local Cached cached;
  if (cached.alpha != alpha || cached.omega != pulse.omega || cached.step_m != grid.step_m) {
    cached.moments = MomentsOf(alpha, pulse.omega, grid.step_m, &grid.cell_turn);
    cached.alpha = alpha;
    cached.omega = pulse.omega;
    cached.step_m = grid.step_m;
  }
  return cached.moments;
}

Grid MakeGrid(const Pulse& pulse, int cells_per_pulse) {
  Grid grid;
  grid.cells_per_pulse = cells_per_pulse;
  grid.step_m = pulse.length_m / cells_per_pulse;
  grid.phase.resize(static_cast<std::size_t>(cells_per_pulse));
  for (int j = 0; j < cells_per_pulse; ++j) {
    const double angle = 2.0 * kPi * j / cells_per_pulse;
    grid.phase[static_cast<std::size_t>(j)] = {std::cos(angle), -std::sin(angle)};
  }
  grid.cell_turn = Turn(pulse.omega * grid.step_m);
  return grid;
}

// The last cut piece's moments, reused when α and length repeat (the
// equal pieces on the overlap ramp).
struct PieceCache {
  PieceMoments moments{};
  double alpha = -1.0;
  double length = -1.0;
};

// Adds the pieces of [x, b) to a cell's integrals c0, cz: cut at segment
// edges (segments end at medium_end at the latest) and at the overlap knee,
// at most kRampPieceMax long on the ramp, clear gaps only turning the
// phasor `at` (e^{-iω(x - origin)}). k advances past the segments behind x;
// t2 carries T² from piece to piece.
void IntegrateCutCell(const Pulse& pulse, const AlphaSegment* seg, int count, double medium_end,
                      double x, double b, Phasor at, int& k, double& t2, PieceCache& cache,
                      double& c0, Phasor& cz) {
  const auto end_of = [&](int index) { return std::min(seg[index].s1, medium_end); };
  while (x < b) {
    while (k < count && end_of(k) <= x) ++k;
    if (k == count || seg[k].s0 >= b) break;  // clear to the cell's end
    if (seg[k].s0 > x) {
      // A clear gap: T² unchanged, the phasor turns.
      at = Mul(at, Turn(pulse.omega * (seg[k].s0 - x)));
      x = seg[k].s0;
    }
    double end = std::min(b, end_of(k));
    if (x < pulse.overlap_full_m) end = std::min({end, pulse.overlap_full_m, x + kRampPieceMax});
    const double d = end - x;
    if (seg[k].alpha != cache.alpha || std::abs(d - cache.length) > 1e-12 * d) {
      cache.moments = MomentsOf(seg[k].alpha, pulse.omega, d);
      cache.alpha = seg[k].alpha;
      cache.length = d;
    }
    const PieceIntegral part =
        IntegratePiece(pulse, pulse.beta_per_alpha * seg[k].alpha * t2, 0.5 * (x + end), cache.moments, at);
    c0 += part.mass;
    cz.re += part.phased.re;
    cz.im += part.phased.im;
    t2 *= cache.moments.decay;
    at = Mul(at, cache.moments.turn);
    x = end;
  }
}

// The strongest grid node of a sweep and its neighbours, or a maximum found
// between nodes in closed form (exact: no refinement).
struct SweepPeak {
  int node = -1;          // index of the best node; -1 = every P was 0
  double value = 0.0;     // P there (1/m²)
  double before = 0.0;    // P at node - 1
  double before2 = 0.0;   // P at node - 2
  double after = 0.0;     // P at node + 1
  bool has_after = false;
  bool exact = false;     // value is the maximum at `range_m`, not at a node
  double range_m = 0.0;   // m, when exact
};

// Where the sweep starts and what it integrates.
struct SweepInput {
  const AlphaSegment* segments;  // ordered, disjoint, α > 0, each with s0 < medium_end
  int segment_count;
  double medium_end; // m: f = 0 beyond (R0: the hard target hides what is behind it)
  double r_start;    // m: first range with f > 0 (>= overlap start)
  double t2_start;   // T²(r_start)
  double origin;     // m: grid node 0 (<= r_start)
  int cells;         // nodes 1 .. cells are visited at most
  double r_end;      // m: no medium beyond (for the early stop)
  double beta_max;   // largest β over the segments, 1/(m sr)
  // Largest β over segments k.. for k < suffix_count (tighter bounds once
  // the densest segment is behind); beta_max beyond.
  const double* beta_suffix_max;
  int suffix_count;
  int min_nodes = 0;  // no early stop before this node (the table's rows)
};

// Evaluates P at the grid nodes y_j = origin + j h, j = 1 .. cells, by the
// running sums of Eq. (1) over the cell integrals of Eq. (2) (f = 0 beyond
// medium_end), calling visit(j, P_j, c0, cz) with c0, cz the integrals of
// cell j - 1 (the cell ending at y_j; ∫ f and ∫ f e^{-iω(r - origin)}, 0 in
// the tail). Stops when no later node can beat the best so far: for
// R' > R = y_j the part of P(R') from r <= R is at most the window's mass
// ∫_{R-L}^{R} f (K <= 1), and with f(r) <= β_ahead T²(R) / r² beyond R
// (ξ <= 1, T² non-increasing) the rest is at most
// β_ahead T²(R) min(1/R - 1/r_end, L / (2 R²)) (∫ K over a pulse is L/2).
// Once no medium is ahead the window's mass alone bounds every later P.
// Nodes jumped over (clear stretches with an empty window, where P = 0, and
// the frozen tail, taken in closed form) are not visited; the table's rows,
// which record every node, have neither. ring0 / ring_z hold the last n cell
// integrals (n = cells per pulse); they need no initialisation.
template <typename Visit>
SweepPeak Sweep(const Pulse& pulse, const Grid& grid, const SweepInput& in, double* ring0,
                Phasor* ring_z, Visit&& visit) {
  const int n = grid.cells_per_pulse;
  const double h = grid.step_m;
  const Phasor* phase = grid.phase.data();
  const AlphaSegment* seg = in.segments;

  // Segment ends as cut by medium_end.
  const auto end_of = [&](int index) { return std::min(seg[index].s1, in.medium_end); };
  int k = 0;  // first segment not wholly behind the current position
  while (k < in.segment_count && end_of(k) <= in.r_start) ++k;
  // β and the moments of a full cell of segment `full_for` (also in the
  // far-field form), loaded when a full cell first needs them.
  int full_for = -1;
  double beta = 0.0;
  PieceMoments full{};
  FarField far{};
  const auto load_full = [&](int index) {
    full_for = index;
    beta = pulse.beta_per_alpha * seg[index].alpha;
    full = FullCellMoments(pulse, grid, seg[index].alpha);
    far = FarFieldOf(full);
  };
  PieceCache cut_piece;

  double t2 = in.t2_start;  // T² at the end of the last integrated piece
  double w0 = 0.0;          // Σ ∫ f over the window
  Phasor wz{};              // Σ ∫ f e^{-iωr} over the window
  int valid_from = 0;       // ring slots of cells before this are stale (zero)
  int last_nonzero = -n;    // last cell with f > 0
  int slot = 0;             // j mod n
  int first_nonzero = -1;   // first cell with f > 0 since valid_from
  // The best node so far, in locals so they stay in registers.
  int best_node = -1;
  double best = 0.0, before = 0.0, before2 = 0.0, after = 0.0, previous = 0.0, previous2 = 0.0;
  bool has_after = false;
  bool exact = false;  // the best is a closed-form maximum at exact_range
  double exact_range = 0.0;
  const auto record = [&](int node, double value, double c0, const Phasor& cz) {
    visit(node, value, c0, cz);
    if (value > best) {
      best_node = node;
      best = value;
      before = previous;
      before2 = previous2;
      has_after = false;
    } else if (best_node == node - 1) {
      after = value;
      has_after = true;
    }
    previous2 = previous;
    previous = value;
  };

  int j = 0;
  for (; j < in.cells && k < in.segment_count; ++j) {
    const double a = in.origin + j * h;
    const double b = a + h;
    double c0 = 0.0;
    Phasor cz{};
    if (seg[k].s0 <= a && b <= end_of(k) && a >= pulse.overlap_full_m && a >= in.r_start) {
      // A full cell in one segment past the overlap ramp (nearly all of them).
      if (full_for != k) load_full(k);
      const PieceIntegral part = FarFieldPiece(beta, t2, a + 0.5 * h, far, phase[slot]);
      c0 = part.mass;
      cz = part.phased;
      t2 *= full.decay;
    } else if (seg[k].s0 <= a && b <= end_of(k) && a >= in.r_start &&
               b <= pulse.overlap_full_m && h <= kRampPieceMax) {
      // A full cell on the overlap ramp.
      if (full_for != k) load_full(k);
      const PieceIntegral part = IntegratePiece(pulse, beta * t2, a + 0.5 * h, full, phase[slot]);
      c0 = part.mass;
      cz = part.phased;
      t2 *= full.decay;
    } else {
      // A cell cut by segment edges, the overlap knee or the start.
      const double x = std::max(a, in.r_start);
      Phasor at = phase[slot];
      if (x > a) at = Mul(at, Turn(pulse.omega * (x - a)));
      IntegrateCutCell(pulse, seg, in.segment_count, in.medium_end, x, b, at, k, t2, cut_piece, c0, cz);
    }

    // Slide the window: drop cell j - n, add cell j.
    if (j - n >= valid_from) {
      w0 -= ring0[slot];
      wz.re -= ring_z[slot].re;
      wz.im -= ring_z[slot].im;
    }
    ring0[slot] = c0;
    ring_z[slot] = cz;
    w0 += c0;
    wz.re += cz.re;
    wz.im += cz.im;
    if (c0 > 0.0) {
      last_nonzero = j;
      if (first_nonzero < valid_from) first_nonzero = j;
    }
    slot = (slot + 1 == n) ? 0 : slot + 1;

    // Eq. (1) at node j + 1: e^{iω y} is the conjugate of phase[(j + 1) mod n].
    const Phasor& p = phase[slot];
    record(j + 1, 0.5 * (w0 - (p.re * wz.re + p.im * wz.im)), c0, cz);

    if (k == in.segment_count) {
      ++j;
      break;  // no medium ahead: the tail below
    }
    // Early stop, checked every kStopCheckCells (it costs a division).
    if (best_node >= 0 && (j & (kStopCheckCells - 1)) == 0 && j >= in.min_nodes) {
      const double ahead = std::max(b, seg[k].s0);
      double future = 0.0;
      if (ahead < in.r_end) {
        const double beta_ahead = k < in.suffix_count ? in.beta_suffix_max[k] : in.beta_max;
        const double inv_ahead = 1.0 / ahead;
        future = beta_ahead * t2 *
                 std::min(inv_ahead - 1.0 / in.r_end, 0.5 * pulse.length_m * inv_ahead * inv_ahead);
      }
      if (w0 + future < best) break;
    }
    // Jump over a clear stretch once the window is empty (P = 0 there).
    if (j - last_nonzero >= n - 1 && seg[k].s0 > b + h) {
      const int next = static_cast<int>(std::floor((seg[k].s0 - in.origin) / h));
      if (next > j + 1) {
        j = next - 1;
        valid_from = next;
        w0 = 0.0;
        wz = Phasor{};
        slot = next % n;
        previous = previous2 = 0.0;
      }
    }
  }

  // The tail: no medium ahead, so the window only empties and every later P
  // is at most its remaining mass w0. Within n cells of the last medium the
  // slots read still hold medium cells, so nothing is written.
  const int tail_start = j;
  for (; k == in.segment_count && j < in.cells && j - last_nonzero < n && w0 >= best; ++j) {
    if (j == tail_start + 1 && first_nonzero >= 0 &&
        std::min(first_nonzero + n, in.cells) >= j + 2) {
      // From node j (the window as it stands) until cell first_nonzero
      // leaves (at iteration first_nonzero + n) the window is frozen and
      // Eq. (1) is a sinusoid in R: P = ½ (w0 - |wz| cos(ωx + φ)),
      // x = R - origin, φ = arg wz, whose maximum ½ (w0 + |wz|) lies at
      // ωx + φ = π (mod 2π). Take its maximum over nodes j .. leave in closed
      // form and jump there.
      const int leave = std::min(first_nonzero + n, in.cells);
      const double x_a = j * h, x_b = leave * h;
      const double magnitude = std::sqrt(wz.re * wz.re + wz.im * wz.im);
      const double phi = std::atan2(wz.im, wz.re);
      const auto sinusoid = [&](double x) {
        return 0.5 * (w0 - magnitude * std::cos(pulse.omega * x + phi));
      };
      const double turns = (kPi - phi - pulse.omega * x_a) / (2.0 * kPi);
      const double x_star = x_a + (turns - std::floor(turns)) * pulse.length_m;
      // P at nodes leave, leave - 1, leave - 2 from one sincos,
      // cos(θ - mωh) = cos θ cos mωh + sin θ sin mωh (phase[m] = e^{-imωh}).
      const double theta_b = pulse.omega * x_b + phi;
      const double cos_b = std::cos(theta_b), sin_b = std::sin(theta_b);
      const auto back = [&](int m) {
        return 0.5 * (w0 - magnitude * (cos_b * phase[m].re - sin_b * phase[m].im));
      };
      const double p_b = back(0), p_b1 = back(1), p_b2 = back(2);
      if (x_star > x_a && x_star < x_b) {
        // The sinusoid's own maximum lies inside: exact, beats every node there.
        const double top = 0.5 * (w0 + magnitude);
        if (top > best) {
          best = top;
          exact = true;
          exact_range = in.origin + x_star;
          best_node = leave;  // later nodes compare against it
        }
      } else if (p_b > best) {
        // Rising to the end: node `leave` is an ordinary node (refined by
        // its neighbours, the next one computed below).
        best = p_b;
        best_node = leave;
        before = p_b1;
        before2 = p_b2;
        has_after = false;
      }
      // Otherwise the maximum over the range is node j, already recorded.
      if (best_node == j) {
        after = sinusoid(x_a + h);  // node j + 1, for the parabola
        has_after = true;
      }
      previous2 = p_b1;
      previous = p_b;
      if (leave >= in.cells) {
        j = leave;
        break;
      }
      j = leave;
      slot = leave % n;
    }
    if (j - n >= valid_from) {
      w0 -= ring0[slot];
      wz.re -= ring_z[slot].re;
      wz.im -= ring_z[slot].im;
    }
    slot = (slot + 1 == n) ? 0 : slot + 1;
    const Phasor& p = phase[slot];
    const int node_before = best_node;
    record(j + 1, 0.5 * (w0 - (p.re * wz.re + p.im * wz.im)), 0.0, Phasor{});
    if (best_node != node_before) exact = false;  // a later node won
  }
  SweepPeak peak{best_node, best, before, before2, after, has_after, exact, exact_range};
  return peak;
}

// Refines a peak by the parabola through the best node and its neighbours;
// returns the range (m) and writes the value. A best node at the end of the
// grid (of the longest grid: at R0 + L/2, its usual end, P falls) takes the
// parabola through itself and the two nodes before when its vertex lies in
// the last cell. Parabolas are exact for P near a smooth maximum up to
// O(h² ΔP'') where a segment edge kinks P''.
double RefinePeak(const SweepPeak& peak, double node_range_m, double h, double upper_range_m,
                  double& value) {
  value = peak.value;
  if (peak.exact) return peak.range_m;
  if (peak.node <= 0) return node_range_m;
  if (!peak.has_after) {
    if (peak.node < 2) return node_range_m;
    // Vertex of the parabola through nodes -2, -1, 0, as an offset from -1.
    const double curvature = peak.before2 - 2.0 * peak.before + peak.value;
    if (!(curvature < 0.0)) return node_range_m;
    const double offset = 0.5 * (peak.before2 - peak.value) / curvature;
    if (!(offset > 0.0 && offset < 1.0)) return node_range_m;
    value = peak.before - 0.25 * (peak.before2 - peak.value) * offset;
    return std::min(node_range_m - h + offset * h, upper_range_m);
  }
  const double curvature = peak.before - 2.0 * peak.value + peak.after;
  if (!(curvature < 0.0)) return node_range_m;
  const double offset = std::clamp(0.5 * (peak.before - peak.after) / curvature, -0.5, 0.5);
  const double range = std::min(node_range_m + offset * h, upper_range_m);
  value = peak.value - 0.25 * (peak.before - peak.after) * ((range - node_range_m) / h);
  return range;
}

// The segments worth integrating (α > 0, s1 > s0), copied only when the
// input has others.
const std::vector<AlphaSegment>& CleanSegments(const std::vector<AlphaSegment>& in,
                                               std::vector<AlphaSegment>& scratch) {
  const auto bad = [](const AlphaSegment& s) { return !(s.alpha > 0.0) || !(s.s1 > s.s0); };
  if (std::none_of(in.begin(), in.end(), bad)) return in;
  scratch.clear();
  for (const AlphaSegment& s : in) {
    if (!bad(s)) scratch.push_back(s);
  }
  return scratch;
}

// ∫_0^r α ds of piecewise-constant α.
double OpticalDepthTo(const std::vector<AlphaSegment>& segments, double r) {
  double depth = 0.0;
  for (const AlphaSegment& s : segments) {
    if (s.s0 >= r) break;
    depth += s.alpha * (std::min(s.s1, r) - s.s0);
  }
  return depth;
}

// Largest β over the first `count` segments, 1/(m sr).
double BetaMax(const Pulse& pulse, const AlphaSegment* segments, int count) {
  double alpha_max = 0.0;
  for (int k = 0; k < count; ++k) alpha_max = std::max(alpha_max, segments[k].alpha);
  return pulse.beta_per_alpha * alpha_max;
}

// Reported range: the peak's R* less the pulse-peak delay cτ_H/2 (a hard
// target's peak at R0 + cτ_H/2 reads R0). R* lies in [overlap start + L/2,
// R0 + L/2] (medium_return.h), so this lies in [overlap start, R0]; the
// clamp only guards the ends against rounding.
double ReportedRange(const Pulse& pulse, double peak_range_m, double hard_range_m) {
  return std::clamp(peak_range_m - 0.5 * pulse.length_m, 0.0, hard_range_m);
}

// H(x) = 1 - e^{-x} (1 + x) = κ² ∫_0^δ u e^{-κu} du at x = κδ: the mass of a
// sheet [0, δ] on the overlap ramp (ξ ∝ u) up to constants. The series
// x²/2 - x³/3 + x⁴/8 below 1e-3, where the closed form cancels (its
// relative error is 2ε/x).
double SheetMass(double x) {
  if (x < 1e-3) return x * x * (0.5 - x * (1.0 / 3.0 - x / 8.0));
  const double em = std::expm1(-x);
  return -em - x * (1.0 + em);
}

// A compact medium: all of it within e - a <= L/2 (a = r_start, e =
// r_end). Then max_R P(R) has a closed form. The periodic extension of
// Eq. (1) over the whole medium,
//   Q(R) = ½ [M0 - Re(e^{iωR} Mz)] = ½ [M0 - |Mz| cos(ωR + φ)],
// M0 = ∫_a^e f, Mz = ∫_a^e f e^{-iωr}, φ = arg Mz,
// bounds P everywhere (P integrates part of the same f ≥ 0 against the same
// K ≥ 0) and equals it for R in [e, a + L], where the window [R - L, R]
// holds every r of the medium. Q' = (ω/2) Im(e^{iωR} Mz) = ∫ f (π/L)
// sin(2π(R - r)/L) dr is ≥ 0 at R = a + L/2 (every R - r in [0, L/2]) and
// ≤ 0 at R = e + L/2 (every R - r in [L/2, L]), so Q's maximum
// ½ (M0 + |Mz|) is reached in [a + L/2, e + L/2] ⊂ [e, a + L], where
// P = Q: it is P's maximum, at R* with ωR* + φ = π (mod 2π), and
// R* <= e + L/2 <= R0 + L/2 as the model requires. M0 and Mz are summed
// over pieces of at most `step_m` (kRampPieceMax on the overlap ramp)
// by Eq. (2), equal within each run of one segment; there is no grid, no
// window to slide and no search.
struct CompactSums {
  double mass;    // M0, 1/m²
  Phasor phased;  // ∫ f e^{-iω(r - a)} dr, 1/m²
};
CompactSums IntegrateCompact(const Pulse& pulse, const AlphaSegment* seg, int count, double r_start,
                             double r_end, double t2_start, double step_m) {
  CompactSums sums{0.0, {0.0, 0.0}};
  double t2 = t2_start;
  Phasor at{1.0, 0.0};  // e^{-iω(x - a)}
  double x = r_start;
  for (int k = 0; k < count; ++k) {
    const double s1 = std::min(seg[k].s1, r_end);
    const double s0 = std::max(seg[k].s0, r_start);
    if (!(s1 > s0)) continue;
    if (s0 > x) {  // a clear gap: T² unchanged, the phasor turns
      at = Mul(at, Turn(pulse.omega * (s0 - x)));
      x = s0;
    }
    const double alpha = seg[k].alpha;
    const double beta = pulse.beta_per_alpha * alpha;
    while (x < s1) {
      const bool ramp = x < pulse.overlap_full_m;
      const double end = ramp ? std::min(s1, pulse.overlap_full_m) : s1;
      const double longest = ramp ? kRampPieceMax : step_m;
      const int pieces = std::max(1, static_cast<int>(std::ceil((end - x) / longest)));
      const double d = (end - x) / pieces;
      const PieceMoments moments = MomentsOf(alpha, pulse.omega, d);
      if (ramp) {
        for (int i = 0; i < pieces; ++i) {
          const PieceIntegral part = IntegratePiece(pulse, beta * t2, x + (i + 0.5) * d, moments, at);
          sums.mass += part.mass;
          sums.phased.re += part.phased.re;
          sums.phased.im += part.phased.im;
          t2 *= moments.decay;
          at = Mul(at, moments.turn);
        }
      } else {
        const FarField far = FarFieldOf(moments);
        for (int i = 0; i < pieces; ++i) {
          const PieceIntegral part = FarFieldPiece(beta, t2, x + (i + 0.5) * d, far, at);
          sums.mass += part.mass;
          sums.phased.re += part.phased.re;
          sums.phased.im += part.phased.im;
          t2 *= moments.decay;
          at = Mul(at, moments.turn);
        }
      }
      x = end;
    }
  }
  return sums;
}

// A medium of moderate extent, L/2 < e - a <= kPrefixMaxCells h: the prefix
// sums of the cell integrals on a grid from a (cells of h cut at segment
// edges, the overlap knee and e), S0_j = ∫_a^{min(a + jh, e)} f and
// Sz_j = ∫ f e^{-iω(r - a)} over the same, so that at every node
// R_j = a + j h Eq. (1) reads
//   P_j = ½ [W0 - Re(e^{iω j h} Wz)], W = S_min(j, C) - S_max(j - n, 0),
// C the cells holding medium: the running sums of Sweep without the ring,
// the record or the early stop (the nodes end at e + L/2, where P's
// maximum lies before: every R - r is then in [L/2, L], so P' <= 0).
// Returns C; prefix0 and prefixz hold C + 1 entries.
constexpr int kPrefixMaxCells = 96;
int PrefixSums(const Pulse& pulse, const Grid& grid, const AlphaSegment* seg, int count,
               double r_start, double r_end, double t2_start, double* prefix0, Phasor* prefixz) {
  const double h = grid.step_m;
  const int cells = std::min(kPrefixMaxCells, static_cast<int>(std::ceil((r_end - r_start) / h)));
  prefix0[0] = 0.0;
  prefixz[0] = Phasor{};
  double t2 = t2_start;
  int k = 0;
  while (k < count && std::min(seg[k].s1, r_end) <= r_start) ++k;
  PieceCache cut_piece;
  int full_for = -1;  // the segment whose full-cell moments are loaded
  PieceMoments full{};
  FarField far{};
  double beta_full = 0.0;
  for (int j = 0; j < cells; ++j) {
    const double a = r_start + j * h;
    const double b = std::min(a + h, r_end);
    const Phasor& cell_phase = grid.phase[static_cast<std::size_t>(j % grid.cells_per_pulse)];
    double c0 = 0.0;
    Phasor cz{};
    if (k < count && seg[k].s0 <= a && a + h <= std::min(seg[k].s1, r_end) &&
        a >= pulse.overlap_full_m) {
      // A full cell in one segment past the overlap ramp (as in Sweep).
      if (full_for != k) {
        full = FullCellMoments(pulse, grid, seg[k].alpha);
        far = FarFieldOf(full);
        beta_full = pulse.beta_per_alpha * seg[k].alpha;
        full_for = k;
      }
      const PieceIntegral part = FarFieldPiece(beta_full, t2, a + 0.5 * h, far, cell_phase);
      c0 = part.mass;
      cz = part.phased;
      t2 *= full.decay;
    } else {
      // Cut by segment edges, the overlap knee or e.
      IntegrateCutCell(pulse, seg, count, r_end, a, b, cell_phase, k, t2, cut_piece, c0, cz);
    }
    prefix0[j + 1] = prefix0[j] + c0;
    prefixz[j + 1] = {prefixz[j].re + cz.re, prefixz[j].im + cz.im};
  }
  return cells;
}

// The general path of Evaluate: any profile, by the closed form of a
// compact medium, the prefix sums or the running sums.
SoftReturn EvaluateGeneral(const Pulse& pulse, const Grid& grid,
                           const std::vector<AlphaSegment>& segments_in, double hard_range_m) {
  // The medium cut at R0; the maximum lies at R <= R0 + L/2 (beyond it P
  // only falls).
  std::vector<AlphaSegment> scratch;
  const std::vector<AlphaSegment>& segments = CleanSegments(segments_in, scratch);
  // The segments starting before R0; the rest is hidden behind the target.
  const int count = static_cast<int>(
      std::partition_point(segments.begin(), segments.end(),
                           [hard_range_m](const AlphaSegment& s) { return s.s0 < hard_range_m; }) -
      segments.begin());
  if (count == 0) return {};
  const double r_start = std::max(pulse.overlap_start_m, segments.front().s0);
  const double r_end = std::min(segments[static_cast<std::size_t>(count - 1)].s1, hard_range_m);
  if (!(r_end > r_start)) return {};
  const double depth_to_start = OpticalDepthTo(segments, r_start);
  const double t2_start = depth_to_start == 0.0 ? 1.0 : std::exp(-2.0 * depth_to_start);
  if (r_end - r_start <= 0.5 * pulse.length_m) {
    // Compact: the closed form of IntegrateCompact, R* - a = (π - φ)/ω
    // (mod L) taken in [L/2, e - a + L/2].
    const CompactSums sums =
        IntegrateCompact(pulse, segments.data(), count, r_start, r_end, t2_start, grid.step_m);
    const double magnitude = std::sqrt(sums.phased.re * sums.phased.re + sums.phased.im * sums.phased.im);
    const double value = 0.5 * (sums.mass + magnitude);
    if (!(value > 0.0)) return {};
    const double extent = r_end - r_start;
    const double centre = 0.5 * (extent + pulse.length_m);
    double offset = (kPi - std::atan2(sums.phased.im, sums.phased.re)) / pulse.omega;
    offset += pulse.length_m * std::round((centre - offset) / pulse.length_m);
    offset = std::clamp(offset, 0.5 * pulse.length_m, extent + 0.5 * pulse.length_m);
    return {ReportedRange(pulse, r_start + offset, hard_range_m), kPi * value};
  }
  const double h = grid.step_m;
  const int n = grid.cells_per_pulse;
  if (r_end - r_start <= kPrefixMaxCells * h) {
    // Moderate extent: P at the nodes from the prefix sums (PrefixSums),
    // the best node refined by its neighbours' parabola (RefinePeak).
    double prefix0[kPrefixMaxCells + 1];
    Phasor prefixz[kPrefixMaxCells + 1];
    const int cells =
        PrefixSums(pulse, grid, segments.data(), count, r_start, r_end, t2_start, prefix0, prefixz);
    const double upper = r_end + 0.5 * pulse.length_m;
    const int nodes = static_cast<int>(std::ceil((upper - r_start) / h)) + 1;
    // P does not fall before a + L/2 (every R - r in [0, L/2]), so the
    // nodes from two before it on hold the maximum and its neighbours.
    const int first = std::max(1, n / 2 - 2);
    SweepPeak peak;
    double previous = 0.0, previous2 = 0.0;
    for (int j = first; j <= nodes; ++j) {
      const int top = std::min(j, cells), bottom = std::max(j - n, 0);
      const double w0 = prefix0[top] - prefix0[bottom];
      const Phasor wz{prefixz[top].re - prefixz[bottom].re, prefixz[top].im - prefixz[bottom].im};
      const Phasor& e = grid.phase[static_cast<std::size_t>(j % n)];  // e^{-iω j h}
      const double value = 0.5 * (w0 - (e.re * wz.re + e.im * wz.im));
      if (value > peak.value) {
        peak = {j, value, previous, previous2, 0.0, false, false, 0.0};
      } else if (peak.node == j - 1) {
        peak.after = value;
        peak.has_after = true;
      }
      previous2 = previous;
      previous = value;
    }
    if (peak.node < 0) return {};
    double value = 0.0;
    const double range = RefinePeak(peak, r_start + peak.node * h, h, upper, value);
    return {ReportedRange(pulse, range, hard_range_m), kPi * value};
  }
  // Nodes land on R0 + L/2, or on the end of the longest grid when that is
  // beyond it.
  const double reach = std::min(hard_range_m + 0.5 * pulse.length_m, r_start + kMaxCells * h);
  const int cells = std::max(1, static_cast<int>(std::ceil((reach - r_start) / h)));
  const double origin = reach - cells * h;
  double beta_suffix_max[kMaxSuffixSegments];
  const int suffix_count = std::min(count, kMaxSuffixSegments);
  const double beta_max = BetaMax(pulse, segments.data(), count);
  if (suffix_count > 0) {
    double running = suffix_count < count ? beta_max : 0.0;
    for (int k = suffix_count - 1; k >= 0; --k) {
      running = std::max(running, pulse.beta_per_alpha * segments[static_cast<std::size_t>(k)].alpha);
      beta_suffix_max[k] = running;
    }
  }
  SweepInput in{segments.data(), count, hard_range_m, r_start, t2_start, origin, cells, r_end,
                beta_max, beta_suffix_max, suffix_count};
  double ring0[kMaxWindowCells];
  Phasor ring_z[kMaxWindowCells];
  const SweepPeak peak =
      Sweep(pulse, grid, in, ring0, ring_z, [](int, double, double, const Phasor&) {});
  if (peak.node < 0) return {};
  double value = 0.0;
  const double range = RefinePeak(peak, origin + peak.node * h, h, reach, value);
  return {ReportedRange(pulse, range, hard_range_m), kPi * value};
}

// A single homogeneous layer [s0, s1] of α in clear air, the commonest
// general profile (a smoke box or bank the ray crosses or ends in): with
// e = min(s1, R0) and depth ℓ = e - s0, the maximum depends on (α, s0, ℓ)
// alone, and is tabulated as ln J = ln(P_max s0² / β) (J tends to a
// constant as α -> 0 and to a function of ℓ and α beyond; s0² takes the
// 1/r² out) and the reported range less s0, on axes log-spaced in α, s0
// and ℓ, interpolated trilinearly. Beyond ℓ = L it is constant: the free
// maximum of a layer lies within L of its start (past s0 + L the whole
// window is medium that only thins, so P falls), and cutting the layer
// behind it changes nothing. The entries come from EvaluateGeneral. Sizes
// from the measured error against Reference (lidar_medium_return_test):
// 40 x 40 x 64 gave 2.7e-3 (the table reads low where ln J is concave in
// ln α), 56 x 56 x 96 1.2e-3, these 6e-4 (524k entries, 4 MB, built in
// 0.2 s). Above 5 1/m the general path's 0.2 m pieces err by 0.1-0.2 % near
// the sensor and the table would add its own, so denser layers are
// integrated.
constexpr double kLayerAlphaMin = 1e-4, kLayerAlphaMax = 5.0;  // 1/m
constexpr double kLayerStartMin = 1.0, kLayerStartMax = 200.0;  // m (and past the overlap ramp)
constexpr double kLayerDepthMin = 0.1;                          // m: thinner ones are one piece
constexpr int kLayerRows = 128, kLayerStarts = 64, kLayerDepths = 64;

struct LayerTable {
  bool valid = false;     // every entry finite (and the axes non-empty)
  double start_min = 0.0;  // m: kLayerStartMin, or full overlap if farther (ξ = 1 on every layer)
  struct Entry {
    float ln_j;      // ln(P_max s0² / β)
    float offset_m;  // reported range - s0, m
  };
  double u0 = 0.0, du = 0.0;  // ln α
  double v0 = 0.0, dv = 0.0;  // ln s0
  double w0 = 0.0, dw = 0.0;  // ln ℓ, up to ln L
  std::vector<Entry> entries;  // [(row * kLayerStarts + start) * kLayerDepths + depth]
};

LayerTable BuildLayerTable(const Pulse& pulse, const Grid& grid) {
  LayerTable t;
  t.start_min = std::max(kLayerStartMin, pulse.overlap_full_m);
  if (!(pulse.length_m > 2.0 * kLayerDepthMin) || !(t.start_min < 0.5 * kLayerStartMax)) return t;
  t.u0 = std::log(kLayerAlphaMin);
  t.du = (std::log(kLayerAlphaMax) - t.u0) / (kLayerRows - 1);
  t.v0 = std::log(t.start_min);
  t.dv = (std::log(kLayerStartMax) - t.v0) / (kLayerStarts - 1);
  t.w0 = std::log(kLayerDepthMin);
  t.dw = (std::log(pulse.length_m) - t.w0) / (kLayerDepths - 1);
  t.entries.resize(static_cast<std::size_t>(kLayerRows) * kLayerStarts * kLayerDepths);
  std::vector<AlphaSegment> layer(1);
  std::size_t at = 0;
  for (int i = 0; i < kLayerRows; ++i) {
    const double alpha = std::exp(t.u0 + i * t.du);
    const double beta = pulse.beta_per_alpha * alpha;
    for (int j = 0; j < kLayerStarts; ++j) {
      const double s0 = std::exp(t.v0 + j * t.dv);
      for (int k = 0; k < kLayerDepths; ++k, ++at) {
        const double end = s0 + std::exp(t.w0 + k * t.dw);
        layer[0] = {s0, end, alpha};
        const SoftReturn soft = EvaluateGeneral(pulse, grid, layer, end);
        t.entries[at] = {static_cast<float>(std::log(soft.strength / (kPi * beta)) + 2.0 * std::log(s0)),
                         static_cast<float>(soft.range_m - s0)};
      }
    }
  }
  t.valid = std::all_of(t.entries.begin(), t.entries.end(), [](const LayerTable::Entry& e) {
    return std::isfinite(e.ln_j) && std::isfinite(e.offset_m);
  });
  return t;
}

// ln x for a normal x > 0, to about 1e-10 relative: the table coordinates
// need far less, and libm's log costs a call. x = 2^e m with m in
// [√½, √2), ln m = 2 atanh(u) = 2 (u + u³/3 + ... + u¹¹/11), u = (m - 1)/(m + 1),
// |u| <= 0.172, so the next term is below 4e-11.
double TableLog(double x) {
  std::uint64_t bits = std::bit_cast<std::uint64_t>(x);
  int exponent = static_cast<int>((bits >> 52) & 0x7ff) - 1023;
  bits = (bits & 0x000fffffffffffffULL) | 0x3ff0000000000000ULL;  // m in [1, 2)
  double m = std::bit_cast<double>(bits);
  if (m > std::numbers::sqrt2) {
    m *= 0.5;
    ++exponent;
  }
  const double u = (m - 1.0) / (m + 1.0);
  const double u2 = u * u;
  const double series =
      u * (2.0 + u2 * (2.0 / 3.0 + u2 * (2.0 / 5.0 + u2 * (2.0 / 7.0 + u2 * (2.0 / 9.0 + u2 * (2.0 / 11.0))))));
  return exponent * std::numbers::ln2 + series;
}

SoftReturn LookUpLayer(const LayerTable& t, double alpha, double beta, double s0, double depth,
                       double hard_range_m) {
  const auto cell = [](double x, int size, int& index) {
    const double f = std::clamp(x, 0.0, size - 1.0);
    index = std::min(static_cast<int>(f), size - 2);
    return f - index;
  };
  int i = 0, j = 0, k = 0;
  // The rays of a scan cross the same few volumes: the last α's logarithm
  // is kept (keyed by value, so the bits are those of computing it afresh).
  thread_local double last_alpha = -1.0, last_ln_alpha = 0.0;
  if (alpha != last_alpha) {
    last_alpha = alpha;
    last_ln_alpha = std::log(alpha);
  }
  const double tu = cell((last_ln_alpha - t.u0) / t.du, kLayerRows, i);
  const double tv = cell((TableLog(s0) - t.v0) / t.dv, kLayerStarts, j);
  const double tw = cell((TableLog(depth) - t.w0) / t.dw, kLayerDepths, k);
  double ln_j = 0.0, offset = 0.0;
  for (int a = 0; a < 2; ++a) {
    for (int b = 0; b < 2; ++b) {
      const LayerTable::Entry* e =
          &t.entries[(static_cast<std::size_t>(i + a) * kLayerStarts + static_cast<std::size_t>(j + b)) *
                         kLayerDepths + static_cast<std::size_t>(k)];
      const double weight = (a ? tu : 1.0 - tu) * (b ? tv : 1.0 - tv);
      ln_j += weight * ((1.0 - tw) * e[0].ln_j + tw * e[1].ln_j);
      offset += weight * ((1.0 - tw) * e[0].offset_m + tw * e[1].offset_m);
    }
  }
  return {std::clamp(s0 + offset, 0.0, hard_range_m), kPi * beta / (s0 * s0) * std::exp(ln_j)};
}

}  // namespace

// The homogeneous table. In a fog from the sensor the free response P(R)
// (the medium not cut) rises to one peak P_peak at R_peak and falls after it
// (checked row by row when the table is built). Cutting the medium at R0
// leaves P_R0(R) = P(R) for R <= R0 and lowers it beyond (f >= 0), so
//   R0 >= R_peak: max_R P_R0 = P_peak, reached at R_peak (nothing beyond R0
//     can beat it, being at most P(R) <= P_peak);
//   R0 <  R_peak: P_R0 still rises at R0 (dP_R0/dR = ∫ f K'(R - r) dr is
//     continuous there and equals P'(R0) > 0, K = sin²(π u / L)), so the
//     maximum M(R0) lies at some R* in (R0, R0 + L/2], where
//       P_R0(R) = ∫_{R-L}^{R0} f(r) K(R - r) dr,
//     a window whose top is fixed at R0 while its bottom moves on.
// So P_peak(α), R_peak(α) are 1D in u = ln α, and M, R* below the peak are 2D
// in u and v = ln δ, δ = R0 - overlap_start. At the junction the two meet
// smoothly: with R0 = R_peak - Δ, the stationarity of P_R0 at R* reads
// P''(R_peak) (R* - R_peak) ≈ f(R0) (π/L)² (R* - R0)², so
// R* - R_peak = O(Δ²), and dM/dR0 = f(R0) K(R* - R0) -> 0 (M is even C²).
// A row's neighbour can therefore be interpolated across its own peak: the
// columns beyond a row's peak hold P_peak and R_peak.
//
// Building a row: one sweep of the free medium on the fine grid (nodes
// y_j = overlap_start + j h) records P(y_j) and the prefix sums of the cell
// integrals, S0_j = Σ_{m<j} ∫_{cell m} f and Sz_j = Σ_{m<j} ∫_{cell m}
// f e^{-iω(r - y_0)}. For R0 in cell c = ⌊δ/h⌋ and j > c Eq. (1) becomes
//   P_R0(y_j) = ½ [W0 - Re(e^{iω(y_j - y_0)} Wz)],
//   W = S_c + ∫_{y_c}^{R0} - S_{max(j-n, 0)},
// O(1) per node (the piece [y_c, R0] by Eq. (2)). R* moves smoothly with R0,
// so a hill climb from the previous column's node finds the best node in a
// few steps, refined by the parabola through it and its neighbours (5 mm
// nodes: the parabola errs by ~h³ |P'''| / P, below 1e-7).
//
// Values are stored as ln J = ln(P / (β e^{-2α overlap_start})): with the
// attenuation to the overlap start and β ∝ α factored out, ln J is smooth in
// ln α (it tends to a constant as α -> 0 and to -2 ln α plus a constant as α
// grows), and M ∝ δ² near the overlap start (a sheet on the linear ramp)
// makes it nearly linear in ln δ there.
struct MediumReturnModel::Table {
  Pulse pulse;
  Grid grid;  // general path
  bool valid = false;  // every row rose to a single peak, and the columns reach past it
  double u0 = 0.0, du = 0.0;
  double v0 = 0.0, dv = 0.0;
  double depth_max = 0.0;          // m: δ of the last column, beyond every row's peak
  std::vector<double> ln_j_peak;   // [row]: ln J of P_peak
  std::vector<double> peak_range;  // [row]: R_peak, m (unshifted)
  // Below the peak, side by side so that one lookup's four corners share
  // two cache lines.
  struct Cut {
    float ln_j;     // ln J of M(R0)
    float range_m;  // R*(R0), m (unshifted)
  };
  std::vector<Cut> cut;  // [row * kTableColumns + column]
  // The single layers' table, built on the first such ray.
  mutable std::once_flag layer_once;
  mutable LayerTable layers;
};

MediumReturnModel::MediumReturnModel(const MediumReturnParams& params) : params_(params) {
  auto table = std::make_shared<Table>();
  table->pulse = MakePulse(params_);
  const Pulse& pulse = table->pulse;
  const int n_general =
      std::clamp(static_cast<int>(std::lround(pulse.length_m / kGridStep)), 8, kMaxWindowCells);
  table->grid = MakeGrid(pulse, n_general);
  const double r_s = pulse.overlap_start_m;
  table->u0 = std::log(kTableAlphaMin);
  table->du = (std::log(kTableAlphaMax) - table->u0) / (kTableRows - 1);
  const auto row_alpha = [&](int i) { return std::exp(table->u0 + i * table->du); };
  // A row's free fog, swept on `grid` from the overlap start for at least a
  // pulse length (past every homogeneous peak, which lies within L/2 + 1 m
  // of it) and on until nothing later can win.
  const auto row_input = [&](const AlphaSegment& fog, const Grid& grid) {
    return SweepInput{&fog, 1, fog.s1, r_s, std::exp(-2.0 * fog.alpha * r_s), r_s,
                      static_cast<int>((kTableRangeMax - r_s) / grid.step_m), kTableRangeMax,
                      pulse.beta_per_alpha * fog.alpha, nullptr, 0, grid.cells_per_pulse};
  };

  // The columns must reach beyond every row's peak: locate the peaks first on
  // the general grid (0.2 m cells, a few µs a row, good to ~1 mm), so that
  // each row is then built and tabulated in one pass over buffers reused from
  // row to row (keeping every row's sums would touch megabytes).
  double depth_max = 0.0;
  {
    double ring0[kMaxWindowCells];
    Phasor ring_z[kMaxWindowCells];
    const double h = table->grid.step_m;
    for (int i = 0; i < kTableRows; ++i) {
      const AlphaSegment fog{0.0, 2.0 * kTableRangeMax, row_alpha(i)};
      const SweepPeak peak = Sweep(pulse, table->grid, row_input(fog, table->grid), ring0,
                                   ring_z, [](int, double, double, const Phasor&) {});
      double value = 0.0;
      const double peak_range = RefinePeak(peak, r_s + peak.node * h, h, kTableRangeMax, value);
      depth_max = std::max(depth_max, peak_range - r_s);
    }
  }
  // A margin for the coarse peaks' error; each fine peak is checked below.
  table->depth_max = depth_max + kTableDepthMargin;
  table->v0 = std::log(kTableDepthMin);
  table->dv = (std::log(table->depth_max) - table->v0) / (kTableColumns - 1);

  // One row per α on the fine grid: P at every node, and the prefix sums of
  // the cell integrals; then M(R0) and R*(R0) at each column (see Table).
  const int n = kTableWindowCells;
  const Grid fine = MakeGrid(pulse, n);
  const double h = fine.step_m;
  std::vector<double> ring0(static_cast<std::size_t>(n));
  std::vector<Phasor> ring_z(static_cast<std::size_t>(n));
  std::vector<double> p;   // [j]: P(y_j)
  std::vector<double> s0;  // [j]: S0_j
  std::vector<Phasor> sz;  // [j]: Sz_j
  const std::size_t entries = static_cast<std::size_t>(kTableRows) * kTableColumns;
  table->ln_j_peak.resize(kTableRows);
  table->peak_range.resize(kTableRows);
  table->cut.resize(entries);
  bool valid = true;
  for (int i = 0; i < kTableRows && valid; ++i) {
    const std::size_t row = static_cast<std::size_t>(i);
    const double alpha = row_alpha(i);
    const double beta = pulse.beta_per_alpha * alpha;
    const AlphaSegment fog{0.0, 2.0 * kTableRangeMax, alpha};
    p.assign(1, 0.0);  // node 0: R = overlap start, P = 0
    s0.assign(1, 0.0);
    sz.assign(1, Phasor{});
    const SweepPeak peak =
        Sweep(pulse, fine, row_input(fog, fine), ring0.data(), ring_z.data(),
              [&](int, double value, double c0, const Phasor& cz) {
                p.push_back(value);
                s0.push_back(s0.back() + c0);
                sz.push_back({sz.back().re + cz.re, sz.back().im + cz.im});
              });
    double peak_value = 0.0;
    const double peak_range = RefinePeak(peak, r_s + peak.node * h, h, kTableRangeMax, peak_value);
    // Single peak: P never falls on the way up. And the columns reach beyond it.
    for (int m = 1; m < peak.node; ++m) {
      if (p[static_cast<std::size_t>(m)] < p[static_cast<std::size_t>(m - 1)]) valid = false;
    }
    if (!(peak_range - r_s + h < table->depth_max)) valid = false;
    const double scale = beta * std::exp(-2.0 * alpha * r_s);
    table->ln_j_peak[row] = std::log(peak_value / scale);
    table->peak_range[row] = peak_range;

    int guess = 1;  // the last column's best node
    for (int column = 0; column < kTableColumns && valid; ++column) {
      const std::size_t at = row * kTableColumns + static_cast<std::size_t>(column);
      const double depth = std::exp(table->v0 + column * table->dv);
      const double r0 = r_s + depth;
      if (r0 >= peak_range) {
        table->cut[at] = {static_cast<float>(table->ln_j_peak[row]), static_cast<float>(peak_range)};
        continue;
      }
      const int c = static_cast<int>(depth / h);                             // R0 in [y_c, y_c+1)
      // The first node beyond R0 + L/2 (the maximum lies before it; the
      // parabola may need it as a neighbour).
      const int top = static_cast<int>((depth + 0.5 * pulse.length_m) / h) + 1;
      if (static_cast<std::size_t>(c) + 1 >= p.size()) {
        valid = false;  // cannot happen: R0 is below the peak, which the row runs past
        break;
      }
      // W's top, S_c + ∫_{y_c}^{R0}, the piece split at the overlap knee.
      double top_mass = s0[static_cast<std::size_t>(c)];
      Phasor top_phased = sz[static_cast<std::size_t>(c)];
      double x = r_s + c * h;
      double t2 = std::exp(-2.0 * alpha * x);
      Phasor phasor = fine.phase[static_cast<std::size_t>(c % n)];
      while (x < r0) {
        const double end = x < pulse.overlap_full_m ? std::min(r0, pulse.overlap_full_m) : r0;
        const PieceMoments moments = MomentsOf(alpha, pulse.omega, end - x);
        const PieceIntegral part =
            IntegratePiece(pulse, beta * t2, 0.5 * (x + end), moments, phasor);
        top_mass += part.mass;
        top_phased.re += part.phased.re;
        top_phased.im += part.phased.im;
        t2 *= moments.decay;
        phasor = Mul(phasor, moments.turn);
        x = end;
      }
      const auto cut = [&](int j) {  // P_R0(y_j)
        if (j <= c) return p[static_cast<std::size_t>(j)];
        const std::size_t low = static_cast<std::size_t>(std::max(j - n, 0));
        const double w0 = top_mass - s0[low];
        const Phasor wz{top_phased.re - sz[low].re, top_phased.im - sz[low].im};
        const Phasor& e = fine.phase[static_cast<std::size_t>(j % n)];  // e^{-iω(y_j - y_0)}
        return 0.5 * (w0 - (e.re * wz.re + e.im * wz.im));
      };
      int j = std::clamp(guess, 1, top);
      while (j < top && cut(j + 1) > cut(j)) ++j;
      while (j > 1 && cut(j - 1) > cut(j)) --j;
      guess = j;
      double value = cut(j);
      double r_star = r_s + j * h;
      if (j < top) {
        const double before = cut(j - 1), after = cut(j + 1);
        const double curvature = before - 2.0 * value + after;
        if (curvature < 0.0) {
          const double offset = std::clamp(0.5 * (before - after) / curvature, -0.5, 0.5);
          value -= 0.25 * (before - after) * offset;
          r_star += offset * h;
        }
      }
      if (!(value > 0.0)) valid = false;  // cannot happen: the medium reaches R0 > overlap start
      table->cut[at] = {static_cast<float>(std::log(value / scale)),
                        static_cast<float>(std::min(r_star, r0 + 0.5 * pulse.length_m))};
    }
  }
  table->valid = valid;
  table_ = std::move(table);
}

SoftReturn MediumReturnModel::Evaluate(const std::vector<AlphaSegment>& segments_in,
                                       double hard_range_m) const {
  const Table& table = *table_;
  const Pulse& pulse = table.pulse;
  if (segments_in.empty() || !(hard_range_m > pulse.overlap_start_m)) return {};

  // Homogeneous from the sensor: the table. Exact when the segment reaches R0
  // (the cut) or every row's peak (then R0 is beyond the peak too, and
  // P_peak is the answer whichever of the two cuts the medium). A start s0
  // in (0, overlap start] scales f by e^{2α s0} and moves nothing.
  // Interpolation error vs Reference, measured over α 0.005 .. 5 1/m and
  // R0 1 .. 150 m (lidar_medium_return_test): strength <= 0.1 % relative
  // (largest for R0 just below the peak, from the bilinear step in ln δ, and
  // at α ≈ 5 1/m from the step in ln α), range <= 1 mm (R_peak(α) alone is
  // interpolated beyond the peak, R*(α, R0) bilinearly below it).
  if (segments_in.size() == 1 && table.valid) {
    const AlphaSegment& s = segments_in.front();
    if (s.alpha >= kTableAlphaMin && s.alpha <= kTableAlphaMax && s.s0 <= pulse.overlap_start_m &&
        s.s1 > s.s0 && s.s1 >= std::min(hard_range_m, pulse.overlap_start_m + table.depth_max)) {
      const double fu = std::min((std::log(s.alpha) - table.u0) / table.du, kTableRows - 1.0);
      const int i = std::min(static_cast<int>(fu), kTableRows - 2);
      const double tu = fu - i;
      const std::size_t row = static_cast<std::size_t>(i);
      const auto lerp_u = [tu](double low, double high) { return (1.0 - tu) * low + tu * high; };
      const double peak_range = lerp_u(table.peak_range[row], table.peak_range[row + 1]);
      double ln_j = 0.0;
      double range = peak_range;
      double power = 1.0;  // the sheet's mass relative to the first column's, below it
      if (hard_range_m >= peak_range) {
        ln_j = lerp_u(table.ln_j_peak[row], table.ln_j_peak[row + 1]);
      } else {
        const double depth = hard_range_m - pulse.overlap_start_m;
        int c = 0;
        double tv = 0.0;
        double sheet = 1.0;  // δ / δ_min below the first column
        if (depth < kTableDepthMin) {
          // A sheet thinner than δ_min on the overlap ramp (0.1 m): at the
          // best R, K = 1 - O((π δ / L)²) = 1 - 1e-5 across it, so M is its
          // mass, β T²(r_s) / (w r_s²) ∫_0^δ u e^{-2αu} (r_s / (r_s + u))² du
          // (w the ramp), and with (r_s / (r_s + u))² ≈ e^{-2u/r_s} (error
          // (δ/r_s)² <= 1.2e-4) that is ∝ H(κδ), κ = 2α + 2/r_s. R* - L/2 is
          // its centroid (K is symmetric about L/2), ≈ r_s + 2δ/3: scaled
          // linearly from the first column.
          const double kappa = 2.0 * s.alpha + 2.0 / pulse.overlap_start_m;
          power = SheetMass(kappa * depth) / SheetMass(kappa * kTableDepthMin);
          sheet = depth / kTableDepthMin;
        } else {
          const double fv = (std::log(depth) - table.v0) / table.dv;
          c = std::min(static_cast<int>(fv), kTableColumns - 2);
          tv = fv - c;
        }
        const Table::Cut* low = &table.cut[row * kTableColumns + static_cast<std::size_t>(c)];
        const Table::Cut* high = low + kTableColumns;
        ln_j = lerp_u((1.0 - tv) * low[0].ln_j + tv * low[1].ln_j,
                      (1.0 - tv) * high[0].ln_j + tv * high[1].ln_j);
        range = lerp_u((1.0 - tv) * low[0].range_m + tv * low[1].range_m,
                       (1.0 - tv) * high[0].range_m + tv * high[1].range_m);
        if (sheet < 1.0) {
          const double centre = pulse.overlap_start_m + 0.5 * pulse.length_m;
          range = centre + (range - centre) * sheet;
        }
      }
      const double beta = pulse.beta_per_alpha * s.alpha;
      const double value = power * beta *
                           std::exp(ln_j - 2.0 * s.alpha *
                                               (pulse.overlap_start_m - std::max(s.s0, 0.0)));
      return {ReportedRange(pulse, range, hard_range_m), kPi * value};
    }
  }

  // A single layer in clear air: its own table (built on first use).
  if (segments_in.size() == 1) {
    const AlphaSegment& s = segments_in.front();
    const double depth = std::min(s.s1, hard_range_m) - s.s0;
    if (s.alpha >= kLayerAlphaMin && s.alpha <= kLayerAlphaMax && s.s0 >= kLayerStartMin &&
        s.s0 <= kLayerStartMax && depth >= kLayerDepthMin) {
      std::call_once(table.layer_once, [&table] { table.layers = BuildLayerTable(table.pulse, table.grid); });
      if (table.layers.valid && s.s0 >= table.layers.start_min) {
        return LookUpLayer(table.layers, s.alpha, pulse.beta_per_alpha * s.alpha, s.s0, depth, hard_range_m);
      }
    }
  }
  return EvaluateGeneral(pulse, table.grid, segments_in, hard_range_m);
}

double MediumReturnModel::StrengthBound(const std::vector<AlphaSegment>& segments,
                                        double hard_range_m, double two_way_transmittance) const {
  const Pulse& pulse = table_->pulse;
  if (!(hard_range_m > pulse.overlap_start_m)) return 0.0;
  double r_first = 0.0;  // 0 = no medium seen yet
  double alpha_max = 0.0;
  for (const AlphaSegment& s : segments) {
    if (!(s.alpha > 0.0) || !(s.s1 > s.s0) || s.s1 <= pulse.overlap_start_m) continue;
    if (s.s0 >= hard_range_m) break;  // ordered: the rest is hidden behind the target
    if (r_first == 0.0) r_first = std::max(s.s0, pulse.overlap_start_m);
    alpha_max = std::max(alpha_max, s.alpha);
  }
  if (r_first == 0.0) return 0.0;
  constexpr double kMargin = 1.01;
  const double absorbed = 0.5 * (1.0 - two_way_transmittance) / (r_first * r_first);
  const double thin = alpha_max * (1.0 / r_first - 1.0 / hard_range_m);
  return kMargin * kPi * pulse.beta_per_alpha * std::min(absorbed, thin);
}

SoftReturn MediumReturnModel::Reference(const std::vector<AlphaSegment>& segments_in,
                                        double hard_range_m, double step_m) const {
  const Pulse& pulse = table_->pulse;
  step_m = std::max(step_m, 1e-5);
  if (!(hard_range_m > pulse.overlap_start_m)) return {};
  // The medium cut at R0.
  std::vector<AlphaSegment> segments;
  for (const AlphaSegment& s : segments_in) {
    if (s.alpha > 0.0 && s.s1 > s.s0 && s.s0 < hard_range_m) {
      segments.push_back({s.s0, std::min(s.s1, hard_range_m), s.alpha});
    }
  }
  if (segments.empty()) return {};
  const double r_first = std::max(pulse.overlap_start_m, segments.front().s0);
  const double r_last = segments.back().s1;
  if (!(r_last > r_first)) return {};
  const double range_end = hard_range_m + 0.5 * pulse.length_m;  // R <= R0 + L/2

  // Optical depth at each segment's start.
  std::vector<double> depth_at_start(segments.size());
  double depth = 0.0;
  for (std::size_t k = 0; k < segments.size(); ++k) {
    depth_at_start[k] = depth;
    depth += segments[k].alpha * (segments[k].s1 - segments[k].s0);
  }
  const auto transmittance2 = [&](double r) {  // T²(r), r in a gap or segment
    double tau = 0.0;
    for (std::size_t k = 0; k < segments.size() && segments[k].s0 < r; ++k) {
      tau = depth_at_start[k] + segments[k].alpha * (std::min(r, segments[k].s1) - segments[k].s0);
    }
    return std::exp(-2.0 * tau);
  };

  // P(R) by composite Simpson on each smooth piece of [R - L, R] that holds
  // medium (split at segment edges, R0 among them, and the overlap knee),
  // steps of at most step_m.
  std::vector<double> cuts;
  const auto soft = [&](double range) {
    const double lo = std::max(range - pulse.length_m, r_first);
    if (!(range > lo)) return 0.0;
    cuts.assign({lo, range});
    for (const AlphaSegment& s : segments) {
      if (s.s0 > lo && s.s0 < range) cuts.push_back(s.s0);
      if (s.s1 > lo && s.s1 < range) cuts.push_back(s.s1);
    }
    if (pulse.overlap_full_m > lo && pulse.overlap_full_m < range) {
      cuts.push_back(pulse.overlap_full_m);
    }
    std::sort(cuts.begin(), cuts.end());
    double total = 0.0;
    for (std::size_t c = 0; c + 1 < cuts.size(); ++c) {
      const double a = cuts[c], b = cuts[c + 1];
      if (!(b > a)) continue;
      const double mid = 0.5 * (a + b);
      const auto seg = std::find_if(segments.begin(), segments.end(), [mid](const AlphaSegment& s) {
        return s.s0 <= mid && mid < s.s1;
      });
      if (seg == segments.end()) continue;  // clear gap, or behind R0
      const double beta = pulse.beta_per_alpha * seg->alpha;
      const double t2_a = transmittance2(a);
      const auto integrand = [&](double r) {
        const double kernel = std::sin(kPi * (range - r) / pulse.length_m);
        return beta * Overlap(pulse, r) * t2_a * std::exp(-2.0 * seg->alpha * (r - a)) / (r * r) *
               kernel * kernel;
      };
      const int halves = std::max(1, static_cast<int>(std::ceil((b - a) / (2.0 * step_m))));
      const double dr = (b - a) / (2 * halves);
      double sum = integrand(a) + integrand(b);
      for (int m = 1; m < 2 * halves; ++m) sum += (m % 2 == 1 ? 4.0 : 2.0) * integrand(a + m * dr);
      total += sum * dr / 3.0;
    }
    return total;
  };

  // Coarse scan every 0.05 m (P is smooth on the scale of L) up to R0 + L/2
  // or until no later R can win:
  // P(R') <= ∫_{R-L}^{r_last} f <= β_max T²(R-L) (1/(R-L) - 1/r_last).
  const double beta_max = BetaMax(pulse, segments.data(), static_cast<int>(segments.size()));
  const double coarse = 0.05;
  double best = 0.0, best_range = r_first;
  for (double range = r_first + coarse;; range += coarse) {
    const double r = std::min(range, range_end);
    const double value = soft(r);
    if (value > best) best = value, best_range = r;
    if (r >= range_end) break;
    const double from = std::max(r - pulse.length_m, r_first);
    const double bound = from < r_last ? beta_max * transmittance2(from) * (1.0 / from - 1.0 / r_last)
                                       : 0.0;
    if (bound < best) break;
  }
  if (!(best > 0.0)) return {};
  // Fine scan around the best coarse point.
  const double lo = std::max(best_range - coarse, r_first);
  const double hi = std::min(best_range + coarse, range_end);
  for (double range = lo; range <= hi; range += step_m) {
    const double value = soft(range);
    if (value > best) best = value, best_range = range;
  }
  return {ReportedRange(pulse, best_range, hard_range_m), kPi * best};
}

}  // namespace gauntlet::sensors::lidar_internal
