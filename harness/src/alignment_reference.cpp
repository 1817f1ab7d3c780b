#include "gauntlet/harness/alignment_reference.h"

#include <algorithm>
#include <unordered_set>

#include "gauntlet/core/axes.h"
#include "gauntlet/estimator/voxel_map.h"

namespace gauntlet::harness {

ReferenceAlignment ComputeReferenceAlignment(const sensors::LabeledScan& scan, const Eigen::Matrix3d& R_BS,
                                             const ReferenceAlignmentParams& params) {
  // Hard returns at their true range along their ray, with the true normal,
  // in body axes about the sensor; the first return of each cube.
  std::vector<estimator::PlaneCorrespondence> returns;
  std::vector<double> ranges;
  std::unordered_set<estimator::VoxelKey, estimator::VoxelKeyHash> seen;
  for (std::size_t i = 0; i < scan.scan.points.size(); ++i) {
    if (scan.labels[i] != sensors::ReturnLabel::kHardTarget) continue;
    const sensors::PointTruth& truth = scan.truth[i];
    const LidarPoint& p = scan.scan.points[i];
    const Eigen::Vector3d ray(p.x, p.y, p.z);
    const Eigen::Vector3d n_S(truth.normal_S[0], truth.normal_S[1], truth.normal_S[2]);
    if (!(ray.norm() > 0.0) || n_S.isZero()) continue;
    ranges.push_back(truth.range_m);
    const Eigen::Vector3d p_B = R_BS * (ray.normalized() * static_cast<double>(truth.range_m));
    if (!estimator::HasVoxelKey(p_B, params.voxel_m)) continue;
    if (!seen.insert(estimator::VoxelKeyOf(p_B, params.voxel_m)).second) continue;
    returns.push_back({p_B, R_BS * n_S, 1.0});
  }
  ReferenceAlignment out;
  out.points = static_cast<int>(returns.size());
  if (returns.empty()) return out;
  std::nth_element(ranges.begin(), ranges.begin() + static_cast<std::ptrdiff_t>(ranges.size() / 2), ranges.end());
  out.moment_scale_m = ranges[ranges.size() / 2];
  out.risk = estimator::ComputeAlignmentRisk(returns, out.moment_scale_m);
  out.weak = estimator::WeakDirections(out.risk, params.max_condition);
  return out;
}

std::vector<std::string> ReferenceAlignmentColumns() {
  std::vector<std::string> out;
  for (std::string_view a : kAxisNames) out.push_back("weak_" + std::string(a));
  for (int k = 1; k <= 6; ++k) out.push_back("gelfand_lambda_" + std::to_string(k));
  out.push_back("gelfand_condition");
  out.push_back("gelfand_weakest_axis");
  out.push_back("points");
  return out;
}

std::vector<double> ReferenceAlignmentValues(const ReferenceAlignment& reference) {
  std::vector<double> out;
  for (const bool w : reference.weak) out.push_back(w ? 1.0 : 0.0);
  for (int k = 0; k < 6; ++k) out.push_back(reference.risk.eigenvalues(k));
  out.push_back(reference.risk.condition_number);
  out.push_back(Index(reference.risk.WeakestAxis()));
  out.push_back(reference.points);
  return out;
}

}  // namespace gauntlet::harness
