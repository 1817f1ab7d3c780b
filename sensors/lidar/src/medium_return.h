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
  // Tabulates the homogeneous case over α and R0 (a few ms).
  explicit MediumReturnModel(const MediumReturnParams& params = {});

  // The soft return of a ray whose medium is `segments` (α at the LiDAR's
  // wavelength, ordered, from MediumState::Segments) and whose hard target
  // (or max range, when none) is at hard_range_m; medium beyond it is
  // ignored (the model's cut at R0). A medium that fills the
  // ray from the sensor uniformly is read from the table (tens of ns); any
  // other profile is integrated on a grid of L/30 ≈ 0.2 m with running sums
  // and closed-form cell integrals (no per-cell exp), stopping as soon as no
  // later R can win (a few hundred ns). Segments with α <= 0 or s1 <= s0 are
  // ignored. Thread-safe; no allocation unless such segments are present.
  SoftReturn Evaluate(const std::vector<AlphaSegment>& segments, double hard_range_m) const;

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
