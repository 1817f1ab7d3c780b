#include "gauntlet/estimator/lidar_preprocess.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

namespace gauntlet::estimator {
namespace {

double Range2(const LidarPoint& p) {
  return static_cast<double>(p.x) * p.x + static_cast<double>(p.y) * p.y + static_cast<double>(p.z) * p.z;
}

}  // namespace

void ObscurantFilterParams::Validate(const SourceLocation& where, std::string_view path) const {
  CheckField(std::isfinite(max_range_m) && max_range_m > 0.0, where, path, "obscurant_max_range_m",
             max_range_m, "must be a finite range > 0 m");
  CheckField(std::isfinite(max_intensity_range2) && max_intensity_range2 >= 0.0, where, path,
             "obscurant_max_intensity_range2", max_intensity_range2, "must be finite and >= 0");
  CheckField(saturation_intensity > 0.0 && saturation_intensity <= 255.0, where, path,
             "obscurant_saturation_intensity", saturation_intensity, "must be in (0, 255]");
}

bool IsObscurantReturn(const LidarPoint& point, const ObscurantFilterParams& params) {
  if (point.intensity >= params.saturation_intensity) return false;
  const double r2 = Range2(point);
  if (r2 > params.max_range_m * params.max_range_m) return false;
  return point.intensity * r2 < params.max_intensity_range2;
}

PreprocessStats PreprocessScan(std::vector<LidarPoint>& points, double min_range_m, double max_range_m,
                               const ObscurantFilterParams* obscurants) {
  PreprocessStats stats;
  stats.input = static_cast<int>(points.size());
  const double lo2 = min_range_m * min_range_m, hi2 = max_range_m * max_range_m;
  std::size_t kept = 0;
  for (const LidarPoint& p : points) {
    const double r2 = Range2(p);
    if (!std::isfinite(r2) || r2 < lo2 || r2 > hi2) {
      ++stats.out_of_range;
      continue;
    }
    if (obscurants != nullptr && IsObscurantReturn(p, *obscurants)) {
      ++stats.obscurant;
      continue;
    }
    points[kept++] = p;
  }
  points.resize(kept);
  stats.kept = static_cast<int>(kept);
  return stats;
}

ScanLineShape ComputeScanLineShape(std::span<const LidarPoint> points, int half_window,
                                   double max_gap_fraction) {
  ScanLineShape out;
  out.curvature.assign(points.size(), std::numeric_limits<float>::quiet_NaN());
  out.offset_m.assign(points.size(), std::numeric_limits<float>::quiet_NaN());
  if (half_window <= 0) return out;
  // Each ring's points in firing order (a counting sort by ring).
  std::uint16_t max_ring = 0;
  for (const LidarPoint& p : points) max_ring = std::max(max_ring, p.ring);
  std::vector<std::uint32_t> start(static_cast<std::size_t>(max_ring) + 2, 0);
  for (const LidarPoint& p : points) ++start[p.ring + 1u];
  for (std::size_t r = 1; r < start.size(); ++r) start[r] += start[r - 1];
  std::vector<std::uint32_t> order(points.size());
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t i = 0; i < points.size(); ++i) order[fill[points[i].ring]++] = static_cast<std::uint32_t>(i);
  }
  const auto w = static_cast<std::size_t>(half_window);
  std::vector<Eigen::Vector3d> p;    // one ring's points
  std::vector<Eigen::Vector3d> sum;  // prefix sums of p
  std::vector<int> jumps;            // prefix counts of steps longer than their gap
  for (std::size_t r = 0; r + 1 < start.size(); ++r) {
    const std::size_t n = start[r + 1] - start[r];
    if (n < 2 * w + 1) continue;
    const std::uint32_t* idx = order.data() + start[r];
    p.resize(n);
    for (std::size_t k = 0; k < n; ++k) p[k] = {points[idx[k]].x, points[idx[k]].y, points[idx[k]].z};
    sum.assign(n + 1, Eigen::Vector3d::Zero());
    for (std::size_t k = 0; k < n; ++k) sum[k + 1] = sum[k] + p[k];
    // Step k joins points k and k + 1; it is a jump when longer than the gap
    // allowed at the nearer end's range.
    jumps.assign(n, 0);
    for (std::size_t k = 0; k + 1 < n; ++k) {
      const double gap = max_gap_fraction * std::min(p[k].norm(), p[k + 1].norm()) + 0.2;
      jumps[k + 1] = jumps[k] + ((p[k + 1] - p[k]).squaredNorm() > gap * gap ? 1 : 0);
    }
    for (std::size_t k = w; k + w < n; ++k) {
      // Steps k − w … k + w − 1 lie inside the window.
      if (jumps[k + w] - jumps[k - w] > 0) continue;
      const Eigen::Vector3d d = (sum[k + w + 1] - sum[k - w]) - static_cast<double>(2 * w + 1) * p[k];
      double spread = 0.0;
      for (std::size_t j = k - w; j <= k + w; ++j) spread += (p[j] - p[k]).norm();
      if (!(spread > 0.0)) continue;
      const double norm = d.norm();
      out.curvature[idx[k]] = static_cast<float>(norm / spread);
      out.offset_m[idx[k]] = static_cast<float>(norm / (2.0 * half_window));
    }
  }
  return out;
}

double MedianRange(std::span<const LidarPoint> points, int max_samples) {
  if (points.empty() || max_samples <= 0) return 0.0;
  const std::size_t n = points.size();
  const std::size_t m = std::min(n, static_cast<std::size_t>(max_samples));
  std::vector<double> r2(m);
  for (std::size_t i = 0; i < m; ++i) r2[i] = Range2(points[i * n / m]);
  const auto mid = r2.begin() + static_cast<std::ptrdiff_t>(m / 2);
  std::nth_element(r2.begin(), mid, r2.end());
  return std::sqrt(*mid);
}

ScaleChoice ChooseScale(double median_range_m, const AdaptiveScaleParams& params) {
  return {std::clamp(params.voxel_fraction * median_range_m, params.min_voxel_m, params.max_voxel_m),
          std::clamp(params.radius_fraction * median_range_m, params.min_radius_m, params.max_radius_m),
          std::clamp(params.moment_fraction * median_range_m, params.min_moment_m, params.max_moment_m)};
}

}  // namespace gauntlet::estimator
