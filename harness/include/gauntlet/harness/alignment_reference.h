// The reference alignment risk of a LiDAR scan (issue 5's precision/recall
// check of the adaptive state direction): the Gelfand matrix of the scan's
// noise-free hard returns with their true surface normals, at the true
// pose, and the axes it calls weak. It is computed from the sensor's truth
// (sensors::PointTruth), which no estimator sees.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "gauntlet/core/diagnostics.h"
#include "gauntlet/core/frames.h"
#include "gauntlet/estimator/lidar_observability.h"
#include "gauntlet/sensors/lidar.h"

namespace gauntlet::harness {

struct ReferenceAlignmentParams {
  // The returns are thinned to one per cube of this edge (body axes, about
  // the sensor), the one fired first, so a surface counts by its area and
  // not by how close it is. m.
  double voxel_m = 0.5;
  // An eigen-direction of C is weak when the largest eigenvalue exceeds its
  // own by more than this factor, and so is the axis that dominates it.
  // The office's scans, well conditioned throughout, stay below 600
  // (VLP-16 on the UGV, 99th percentile 566); the long corridor's plain
  // middle reaches 1e30 along x.
  double max_condition = 1000.0;
};

struct ReferenceAlignment {
  // C = Σ [n; (p × n)/L][…]ᵀ over the thinned returns, p about the sensor
  // and n in body axes, L the median range of all hard returns (as the
  // LiDAR-inertial odometry's adaptive scale makes moments commensurable
  // with normals).
  estimator::AlignmentRisk risk;
  double moment_scale_m = 0.0;
  int points = 0;              // thinned returns
  std::array<bool, 6> weak{};  // 6-axis order
};

// The reference of one scan from a sensor mounted with rotation R_BS in
// the body. No hard return: zero points, nothing weak, C = 0.
ReferenceAlignment ComputeReferenceAlignment(const sensors::LabeledScan& scan, const Eigen::Matrix3d& R_BS,
                                             const ReferenceAlignmentParams& params = {});

// One row per scan for a table keyed by the scan's end (when an estimator
// receives it): weak_<axis> (0/1), gelfand_lambda_1..6, gelfand_condition,
// points.
std::vector<std::string> ReferenceAlignmentColumns();
std::vector<double> ReferenceAlignmentValues(const ReferenceAlignment& reference);

}  // namespace gauntlet::harness
