// lidar_preprocess: what the LiDAR front end does to a scan before
// registration (Super Odometry, "Adaptive Parameter Tuning"; DESIGN §4):
// drop returns outside the trusted range, drop returns from airborne
// obscurants (smoke, fog, dust), and measure the scale of the surroundings
// so the voxel size and neighbour radius can follow it (a stairwell is not
// an open field).
//
// Obscurant returns are told from hard targets by physics, not by a learned
// classifier. A hard target of reflectivity ρ at range R, seen at incidence
// θ, returns intensity i = K ρ cos θ / R² (DESIGN §3), so i R² = K ρ cos θ:
// the product is independent of range and, for any surface the robot cares
// about, of order K/10 and more. The soft return of a participating medium
// comes from the backscatter of the pulse within a metre or two of the
// sensor and is weak: i R² is orders of magnitude smaller. A return with
// i R² below a threshold, inside a near range, and not saturated, is an
// obscurant.
#pragma once

#include <span>
#include <string_view>
#include <vector>

#include "gauntlet/core/error.h"
#include "gauntlet/core/messages.h"

namespace gauntlet::estimator {

// Parameters of the obscurant filter; a scenario sets them as estimator
// parameters (obscurant_*).
struct ObscurantFilterParams {
  // Returns farther than this are never classed as obscurants: a medium's
  // soft return peaks within about 2/α of the sensor (1 m in α = 2/m smoke,
  // 4 m in thin fog). m, > 0.
  double max_range_m = 6.0;
  // Threshold on i R² (intensity units · m²) below which a return is an
  // obscurant. With the presets' K = 25000, a hard target with ρ cos θ ≥
  // 0.02 has i R² ≥ 500. The medium returns of DESIGN §3's smoke read about
  // 10 · 1.1² ≈ 12 at full density and up to 350 in the thin smoke of a
  // ramp (measured in tests/harness/lidar_inertial_test.cpp, where the
  // weakest wall return reads 858). ≥ 0.
  double max_intensity_range2 = 500.0;
  // Saturated returns (intensity at or above this) come from something bright
  // and near, never from a medium. (0, 255].
  double saturation_intensity = 255.0;

  // Throws InputError naming the field, the value and the rule.
  void Validate(const SourceLocation& where = {}, std::string_view path = "estimator") const;
};

// Whether one return is an obscurant by the rule of the file comment.
bool IsObscurantReturn(const LidarPoint& point, const ObscurantFilterParams& params);

// Counts of one preprocessing pass, for per-scan diagnostics.
struct PreprocessStats {
  int input = 0;           // points in the scan
  int out_of_range = 0;    // non-finite, nearer than min or farther than max range
  int obscurant = 0;       // removed by the obscurant filter
  int kept = 0;
};

// Removes, in place and keeping the order, returns that are not finite or
// whose range lies outside [min_range_m, max_range_m], and, when `obscurants`
// is given, the obscurant returns.
PreprocessStats PreprocessScan(std::vector<LidarPoint>& points, double min_range_m, double max_range_m,
                               const ObscurantFilterParams* obscurants);

// Scan-line shape (after LOAM, Zhang & Singh 2014): for each point p_i,
// with the `half_window` points before and after it on its own ring (in
// firing order), its offset from their centroid and its curvature,
//   offset_i = ‖Σ_j (p_j − p_i)‖ / (2 half_window)                 (m),
//   c_i      = ‖Σ_j (p_j − p_i)‖ / Σ_j ‖p_j − p_i‖  ∈ [0, 1],
// LOAM's sum of differences, normalised by the neighbours' spread so it
// depends neither on range nor on angular resolution: about 0 where the
// ring runs straight through p_i (a plane, a smooth surface), cos(θ/2) at a
// corner whose sides meet at angle θ (0.71 for a right angle). Range noise
// alone makes c large where the neighbours are closer together than the
// noise, so an edge also needs an offset well above the noise (IsEdge).
// Only edges are matched against map lines: a ring's arc across a floor or
// a wall looks like a line to a small neighbourhood search, and matching it
// as one pins the scan to where the previous sweep's ring lay. Points
// without a full window on their ring, or whose window crosses a depth jump
// (two consecutive points farther apart than `max_gap_fraction` ‖p_i‖ +
// 0.2 m: an occlusion boundary, whose edge moves with the viewpoint), get
// NaN.
// `points` are in firing order (the driver's order).
struct ScanLineShape {
  std::vector<float> curvature;  // c_i, one per point
  std::vector<float> offset_m;   // offset_i, m, one per point
};
ScanLineShape ComputeScanLineShape(std::span<const LidarPoint> points, int half_window = 5,
                                   double max_gap_fraction = 0.1);

// Whether point i is an edge: c_i > min_curvature and offset_i > min_offset_m.
inline bool IsEdge(const ScanLineShape& shape, std::size_t i, double min_curvature, double min_offset_m) {
  return shape.curvature[i] > min_curvature && shape.offset_m[i] > min_offset_m;
}

// The scale of the surroundings: the median range of the points, m (0 for
// no points). Uses up to `max_samples` points spread evenly over the scan,
// so its cost is bounded; deterministic.
double MedianRange(std::span<const LidarPoint> points, int max_samples = 2048);

// How the front end's lengths follow the scale of the surroundings: each is
// `fraction` of the median range, clamped to [min, max].
// The defaults keep a VLP-16 scan of an office (median range about 2 m) at
// 1000–2000 points and give an open field (15–30 m) 1 m voxels.
struct AdaptiveScaleParams {
  double voxel_fraction = 0.2;       // scan downsampling voxel per metre of median range
  double min_voxel_m = 0.2;
  double max_voxel_m = 1.0;
  double radius_fraction = 0.5;      // neighbour radius per metre of median range
  double min_radius_m = 0.5;
  double max_radius_m = 3.0;
  // The moment scale L of the observability analysis (ObservabilityParams)
  // per metre of median range: rotating by δθ moves a point at range L by
  // L δθ, so at L = the median range the typical return weighs rotation and
  // translation alike. A fixed L = 1 m lets every return beyond a metre vote
  // for rotation and reads an ordinary room as weak in translation.
  double moment_fraction = 1.0;
  double min_moment_m = 0.5;
  double max_moment_m = 50.0;
};

// The lengths for a median range, m.
struct ScaleChoice {
  double scan_voxel_m = 0.0;
  double neighbour_radius_m = 0.0;
  double moment_scale_m = 1.0;
};
ScaleChoice ChooseScale(double median_range_m, const AdaptiveScaleParams& params);

}  // namespace gauntlet::estimator
