// Returns of a LiDAR pulse from an airborne medium (fog, smoke, dust), after
// Hahner et al., "Fog Simulation on Real LiDAR Point Clouds for 3D Object
// Detection in Adverse Weather", ICCV 2021 (DESIGN §3). Internal to
// gauntlet_sensors_lidar.
//
// Strengths are in the units of a clear-air hard return, ρ cos θ / R² (1/m²),
// so a sensor turns any of them into intensity with one constant. A
// Lambertian hard target of reflectivity ρ at incidence θ has reflectance
// β_t = ρ cos θ / π (1/sr); with the transmitted pulse
// P(t) = P0 sin²(π t / 2τ_H) on [0, 2τ_H], the received power at range R is
// the pulse convolved with the channel response, so the hard return's peak is
// C β_t T²(R0) / R0², R0 the hard target's range, and the medium's (soft)
// return is
//   P_soft(R) = C ∫_{max(R - cτ_H, 0)}^{min(R, R0)} β(r) ξ(r) T²(r) / r² · sin²(π (R - r) / (cτ_H)) dr,
// the medium cut at R0 (what lies behind the target is hidden), T²(r) =
// exp(-2 ∫_0^r α ds) the two-way transmittance, β = 0.046 / MOR the
// backscatter (MOR = ln 20 / α of the local α at the LiDAR's wavelength),
// ξ(r) the transmitter-receiver overlap, 0 below 0.9 m rising linearly to 1
// at 1.0 m. The soft strength reported is π max_{R <= R0 + cτ_H/2} ∫ ...:
// the receiver sees the medium's echo at every echo position, also where it
// overlaps the hard return's, and beyond R0 + cτ_H/2 every r <= R0 is past
// the kernel's peak, so P_soft only falls there (this is its maximum over
// all R). The range reported is R* - cτ_H/2 for the R* where the maximum is
// reached: the pulse-peak delay is removed as for the hard return, whose
// peak at R0 + cτ_H/2 reads R0 (Hahner's x - τ_H c/2 shift), so a thin sheet
// of medium at r reads r and dense smoke reads about 1 m, however near the
// target. It lies in [overlap start, R0]: R* <= R0 + cτ_H/2, and P_soft
// still rises while R < r_first + cτ_H/2 (r_first >= overlap start the
// nearest medium seen), every r of the window being on the kernel's rising
// half.
#pragma once

#include <memory>
#include <vector>

#include "gauntlet/sensors/medium.h"

namespace gauntlet::sensors::lidar_internal {

struct MediumReturnParams {
  double pulse_half_power_width_s = 20e-9;  // τ_H, s
  double overlap_start_m = 0.9;             // ξ = 0 below, m
  double overlap_full_m = 1.0;              // ξ = 1 above, m
  double backscatter_coefficient = 0.046;   // β MOR, dimensionless (Hahner: 0.046)
};

// The strongest point of the medium's return along one ray.
struct SoftReturn {
  double range_m = 0.0;   // m, where the soft return peaks, as the sensor reads it (R* - cτ_H/2,
                          // in [overlap start, R0])
  double strength = 0.0;  // in units of ρ cos θ / R² (1/m²); 0 = none
};

class MediumReturnModel {
 public:
  // Tabulates the homogeneous case over α and R0 (a few ms); the single
  // layers' table waits for its first ray.
  explicit MediumReturnModel(const MediumReturnParams& params = {});

  // The soft return of a ray whose medium is `segments` (α at the LiDAR's
  // wavelength, ordered, from MediumState::Segments) and whose hard target
  // (or max range, when none) is at hard_range_m; medium beyond it is
  // ignored (the model's cut at R0). A medium that fills the
  // ray from the sensor uniformly is read from the table (tens of ns), and
  // so is a single layer in clear air (α <= 5 1/m, starting 1-200 m out)
  // from a second table, built on the first such ray (0.2 s, 4 MB). Any
  // other profile is integrated in pieces of at most L/30 ≈ 0.2 m with
  // closed-form piece integrals (no per-piece exp): a medium within L/2 of
  // its nearest part has its maximum in closed form; one up to 96 cells
  // deep takes P at the nodes from prefix sums; a deeper one is swept with
  // running sums, stopping as soon as no later R can win (each a few
  // hundred ns). Segments with α <= 0 or s1 <= s0 are ignored. Thread-safe;
  // no allocation unless such segments are present, besides the layer
  // table's once.
  SoftReturn Evaluate(const std::vector<AlphaSegment>& segments, double hard_range_m) const;

  // An upper bound on Evaluate(segments, hard_range_m).strength that costs
  // no integral, so that a ray whose medium return cannot be detected, or
  // cannot outshine its hard return, skips Evaluate. two_way_transmittance
  // is exp(-2 Σ α (s1 - s0)) over `segments` (what the caller attenuates
  // its hard return by). With K <= 1, ξ <= 1, r >= r_first (the nearest
  // medium at or beyond the overlap start, before R0) and β = b α (b the
  // backscatter per extinction, a constant):
  //   max_R P(R) <= ∫ f dr <= b / r_first² ∫ α T² dr
  //               = b (T²(r_first) - T²(R0)) / (2 r_first²)
  //              <= b (1 - two_way_transmittance) / (2 r_first²),
  // the light the medium removes, all of it scattered back from the nearest
  // medium; and <= b α_max (1/r_first - 1/R0) (T² <= 1), the smaller for a
  // thin medium. It is tight for a thin sheet (max_R P -> its mass), and
  // carries a 1 % margin over Evaluate's error against the exact integral
  // (at most 0.1 % on the fog table and 0.07 % on the layer table, 0.03 %
  // on the general path below 5 1/m and 0.2 % above).
  double StrengthBound(const std::vector<AlphaSegment>& segments, double hard_range_m,
                       double two_way_transmittance) const;

  // The same by direct quadrature (slow; for tests): composite Simpson on
  // each smooth piece of [R - cτ_H, min(R, R0)] with steps of at most
  // step_m (> 0), over R <= R0 + cτ_H/2 every 0.05 m, then every step_m
  // around the best.
  SoftReturn Reference(const std::vector<AlphaSegment>& segments, double hard_range_m,
                       double step_m = 0.002) const;

  const MediumReturnParams& params() const { return params_; }

 private:
  MediumReturnParams params_;
  struct Table;
  std::shared_ptr<const Table> table_;
};

}  // namespace gauntlet::sensors::lidar_internal
