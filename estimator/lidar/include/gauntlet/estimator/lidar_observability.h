// lidar_observability: the degeneracy and observability math behind the
// first two levels of Super Odometry's hierarchy (DESIGN §4). Level 1,
// adaptive feature selection, weighs each correspondence by the PCA shape of
// its map neighbourhood (line, plane, point). Level 2, adaptive state
// direction, asks before the solve how well each of the six pose directions
// is constrained by the scan's point-to-plane correspondences: per-
// correspondence observability vectors voted into six confidences γ, and the
// Gelfand alignment-risk matrix with its eigen-analysis. The estimator scales
// LiDAR information along axis i by γ_i and the prior's by 1 − γ_i.
//
// Pure math on Eigen values: no state, no I/O, no dependency beyond core.
//
// Conventions (core/axes.h, DESIGN §1):
// - Every 6-vector and 6×6 matrix here is in the project's 6-axis order
//   [x, y, z, roll, pitch, yaw], translation first, body frame. The paper
//   writes rotation first; each function that follows one of its equations
//   says where it reorders.
// - Moments are taken about the sensor origin S and expressed in body axes B
//   (p_SP_B × n_B), never about the world origin: a moment arm measured from
//   the world origin grows with the distance to it, lets rotation swamp
//   translation far away and ties the answer to where the world happens to be
//   placed. Moments about the sensor make every result here invariant to the
//   world placement of the scene.
#pragma once

#include <array>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/axes.h"
#include "gauntlet/core/error.h"
#include "gauntlet/core/frames.h"

namespace gauntlet::estimator {

// -------------------------------------------------------------- level 1

// Whether a neighbourhood had a shape PcaWeights could measure.
enum class NeighbourhoodStatus {
  kOk,            // at least 3 points with a non-zero spread
  kTooFewPoints,  // fewer than 3 points: no plane can be fitted
  kCoincident,    // all points at one place (spread at round-off level)
  kNonFinite,     // a coordinate is NaN or infinite
};

// Name of a status ("ok", "too_few_points", "coincident", "non_finite").
std::string_view ToString(NeighbourhoodStatus status);

// The PCA shape of a neighbourhood of map points (Super Odometry, "Adaptive
// Feature Selection"; Demantké et al. 2011). Copyable value.
// When status != kOk every weight and the planarity are 0, the eigenvalues are
// 0, and normal and line_direction hold the placeholders below; nothing here
// should be used to build a residual.
struct FeatureWeights {
  NeighbourhoodStatus status = NeighbourhoodStatus::kTooFewPoints;
  int num_points = 0;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();  // m, frame of the input points
  // σ1 ≥ σ2 ≥ σ3 ≥ 0: eigenvalues of the population covariance
  // (1/N) Σ (q − centroid)(q − centroid)ᵀ, m².
  Eigen::Vector3d eigenvalues = Eigen::Vector3d::Zero();
  // The paper's weights with μ = σ1 + σ2 + σ3. They sum to σ1/μ, not 1, and
  // reach: a line w_line = 1; a plane with equal in-plane spread w_plane = 1/2
  // (σ1 = σ2 caps it there); an isotropic blob w_point = 1/3.
  double w_line = 0.0;     // (σ1 − σ2)/μ, linearity, [0, 1]
  double w_plane = 0.0;    // (σ2 − σ3)/μ, [0, 1/2]
  double w_point = 0.0;    // σ3/μ, scatter, [0, 1/3]
  // a_2D = (σ2 − σ3)/σ1 in [0, 1] (Demantké's normalisation by σ1): 1 for a
  // plane with equal in-plane spread, 0 for a line or a blob; the Obs_i scale.
  double planarity = 0.0;
  // Unit eigenvector of σ3, the plane normal; its sign is arbitrary (nothing
  // in this file depends on it). Ill-defined when σ2 = σ3 (a line or a
  // sphere), where planarity is 0 and Obs_i vanishes.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  // Unit eigenvector of σ1, the line direction; sign arbitrary.
  Eigen::Vector3d line_direction = Eigen::Vector3d::UnitX();

  bool ok() const { return status == NeighbourhoodStatus::kOk; }
};

// Computes the PCA shape of the points (any one frame, m). The covariance is
// taken about the centroid in two passes, so neighbourhoods far from the
// origin (1 km) lose no precision. Super Odometry, "Adaptive Sensor Fusion":
// w_line = (σ1−σ2)/μ, w_plane = (σ2−σ3)/μ, w_point = σ3/μ; a_2D = (σ2−σ3)/σ1.
FeatureWeights PcaWeights(std::span<const Eigen::Vector3d> points);

// -------------------------------------------------------------- level 2

// One point-to-plane correspondence as the adaptive state direction sees it.
struct PlaneCorrespondence {
  // The scan point P relative to the sensor origin S, in body axes, m.
  Eigen::Vector3d p_SP_B = Eigen::Vector3d::Zero();
  // Unit normal of the matched map plane, in body axes (sign irrelevant).
  Eigen::Vector3d n_B = Eigen::Vector3d::UnitZ();
  // a_2D of the plane's neighbourhood (FeatureWeights::planarity), [0, 1].
  double planarity = 1.0;
};

// Builds a correspondence from world quantities at the registration's initial
// guess: X_WB_init the body pose, p_BS_B the sensor origin in the body,
// p_WP_W the scan point after the initial guess (T_init p_i in the paper),
// n_W the matched plane's unit normal. Returns
//   p_SP_B = R_WBᵀ (p_WP_W − p_WB_W) − p_BS_B,   n_B = R_WBᵀ n_W.
// (A scan point given in the sensor frame needs no world round trip:
// p_SP_B = R_BS p_SP_S.)
PlaneCorrespondence MakePlaneCorrespondence(const Pose& X_WB_init,
                                            const Eigen::Vector3d& p_BS_B,
                                            const Eigen::Vector3d& p_WP_W,
                                            const Eigen::Vector3d& n_W, double planarity);

// How correspondences vote for the axes they constrain.
enum class LabelVote {
  // Each correspondence labels the one axis of its largest Obs_i entry among
  // all six, γ_i = 6 N_i / N_total (the paper as written). The comparison
  // sets a moment (m, scaled by 1/L) against a unitless normal, so the
  // answer depends on L: at L = 1 m every return beyond a metre votes for a
  // rotation and an ordinary room reads weak in all three translations.
  kSixWay,
  // Each correspondence labels its largest translation entry and its largest
  // rotation entry, and each group shares its own votes:
  // γ_i = 3 N_i / N_trans for translations, 3 N_i / N_rot for rotations.
  // Independent of L.
  kPerGroup,
  // Like kPerGroup, but each correspondence splits its one vote per group
  // over the group's axes in proportion to the squares of its entries (its
  // share of the point-to-plane information along each axis), instead of
  // giving it all to the largest: a floor point constrains roll and pitch
  // both, a wall point yaw and (a little) roll. Counts are then fractional
  // (label_counts holds them rounded). The default.
  kSoft,
};

// Name of a vote ("six_way", "per_group", "soft").
std::string_view ToString(LabelVote vote);

// Tunable parameters of the adaptive state direction; a scenario sets them
// under estimator.<name>.observability.
struct ObservabilityParams {
  // Length L that makes a moment commensurable with a normal: the rotation
  // entries of Obs_i and the rotation rows of the Gelfand Jacobian are
  // (p × n)/L, so a plane seen L metres from the sensor constrains rotation
  // as strongly as translation. The paper's formula compares the moment in
  // metres with the unitless normal, which is L = 1 m. The vote depends on
  // it: at 1 m, translation votes come only from returns within about a
  // metre of the foot of each wall's perpendicular, so walls far away read
  // as weak translation (a 12 m hall: γ_x ≈ 0.10). m, > 0.
  double moment_scale_m = 1.0;
  // An axis whose confidence γ_i is below this is flagged weak and takes a
  // prior from another source. [0, 1]. At the defaults a closed 6 m × 5 m
  // room reads ≥ 0.39 on every axis and a corridor's axis reads 0.
  double weak_confidence_threshold = 0.1;
  // How correspondences vote (LabelVote).
  LabelVote vote = LabelVote::kSoft;
  // The alignment risk's say: an axis with γ below the threshold is flagged
  // only when the scan's Gelfand matrix (moments over moment_scale_m) also
  // has a direction dominated by that axis whose eigenvalue lies more than
  // this factor below the largest (WeakDirections). The share of votes says
  // which axes few correspondences hold; the eigen-analysis says whether
  // those few still hold it. 0: γ alone, as the paper. ≥ 0.
  double max_condition = 1000.0;

  // Throws InputError naming the field, the value and the rule.
  void Validate(const SourceLocation& where = {},
                std::string_view path = "estimator.observability") const;
};

// The observability vector of one correspondence in the 6-axis order,
// Super Odometry supplementary "Observability Estimation for Adaptive State
// Direction", reordered translation first:
//   Obs_i = a_2D² [|n·X|, |n·Y|, |n·Z|, |C·X|/L, |C·Y|/L, |C·Z|/L],
//   C = p_SP_B × n_B,
// X, Y, Z the body axes and L = moment_scale_m (the paper lists the three
// |C·…| entries first). Entries ≥ 0; all 0 when planarity is 0.
// Precondition: moment_scale_m > 0.
Vector6d ObservabilityVector(const PlaneCorrespondence& c, double moment_scale_m = 1.0);

// The axis of the largest entry of an observability vector, the label of its
// correspondence; ties go to the first axis in the 6-axis order.
Axis DominantAxis(const Vector6d& v);

// The six confidences of one scan from its label counts.
struct DirectionConfidence {
  // N_i: labels given to each axis, 6-axis order.
  std::array<int, 6> label_counts{};
  // Correspondences that carry a label; those whose Obs_i is all zero
  // (planarity 0) carry none and are not counted.
  int num_labelled = 0;
  // γ_i = |group| N_i / N_group clamped to [0, 1] (Super Odometry, "Adaptive
  // State Direction"; the group is all six axes for kSixWay, the three
  // translations or the three rotations for kPerGroup): 1 where an axis gets
  // at least its uniform share of labels. 0 in a group without labels
  // (nothing constrains it).
  Vector6d gamma = Vector6d::Zero();

  // Σ_cov = diag(γ_trans, γ_rot), ibid. A confidence in [0, 1] per axis,
  // not a covariance, though the paper calls it one: large means well
  // observed. Use it as an information scale (SplitInformation), never as a
  // variance.
  Matrix6d SigmaCov() const { return gamma.asDiagonal(); }
};

// γ from label counts (each ≥ 0) under a vote; num_labelled is Σ N_i for
// kSixWay and the larger group total for kPerGroup.
DirectionConfidence ConfidenceFromCounts(const std::array<int, 6>& label_counts,
                                         LabelVote vote = LabelVote::kSixWay);

// Labels each correspondence (kSixWay: DominantAxis(ObservabilityVector(c,
// L)); kPerGroup: the dominant translation and the dominant rotation entry)
// and returns the counts and γ.
DirectionConfidence ComputeDirectionConfidence(std::span<const PlaneCorrespondence> correspondences,
                                               double moment_scale_m = 1.0,
                                               LabelVote vote = LabelVote::kSixWay);

// The Gelfand alignment-risk matrix of a scan and its eigen-analysis
// (Super Odometry supplementary "Predicting Alignment Risk in Point Cloud
// Registration"; Gelfand et al. 2003).
struct AlignmentRisk {
  // C = Σ J_i J_iᵀ with J_i = [n_i; (p_i × n_i)/L], 6-axis order (the paper
  // writes [p × n; n]). The Gauss-Newton information of point-to-plane ICP
  // per unit residual variance; the rotation block is per (L·rad)².
  Matrix6d information = Matrix6d::Zero();
  // λ1 ≤ … ≤ λ6, eigenvalues of C, ≥ 0 up to round-off.
  Vector6d eigenvalues = Vector6d::Zero();
  // Unit eigenvectors, column k for eigenvalues(k), 6-axis order.
  Matrix6d eigenvectors = Matrix6d::Identity();
  // λ6 / λ1; +infinity when λ1 ≤ 0 (an unconstrained direction) or C = 0.
  double condition_number = 0.0;

  // The least constrained motion: the eigenvector of λ1 (sign arbitrary).
  Vector6d WeakestDirection() const { return eigenvectors.col(0); }
  // The axis with the largest |component| of WeakestDirection().
  Axis WeakestAxis() const;
};

// The axes of the weak directions of C: each eigen-direction whose
// eigenvalue lies more than `max_condition` below the largest marks the
// axis that dominates it (none when C = 0). max_condition > 0.
std::array<bool, 6> WeakDirections(const AlignmentRisk& risk, double max_condition);

// Builds C from the correspondences and decomposes it. L = moment_scale_m
// (> 0) sets the units of the rotation rows; it changes the condition number
// but not which direction is null. Planarity does not enter (Gelfand's
// matrix is unweighted).
AlignmentRisk ComputeAlignmentRisk(std::span<const PlaneCorrespondence> correspondences,
                                   double moment_scale_m = 1.0);

// Flags axes whose confidence is below the threshold: weak[i] = γ_i < threshold.
std::array<bool, 6> FlagWeakAxes(const Vector6d& gamma, double threshold);

// Per-axis information scales of the two sources sharing an axis (DESIGN §4):
// LiDAR information along axis i is scaled by γ_i, the prior's by 1 − γ_i,
// so lidar + prior = 1 on every axis. The paper writes this as
// Cov_prior = I − Cov with Cov = Σ_cov (supplementary "Relative Pose Prior for
// Mitigating LiDAR Degeneracy").
struct InformationSplit {
  Vector6d lidar = Vector6d::Zero();  // γ, clamped to [0, 1]
  Vector6d prior = Vector6d::Ones();  // 1 − γ
};

// The split for confidences γ (values outside [0, 1] are clamped).
InformationSplit SplitInformation(const Vector6d& gamma);

// Scales a symmetric information matrix per axis: D Λ D with
// D = diag(√scale), so diagonal entry i is multiplied by scale_i and the
// result stays symmetric positive semi-definite. 6-axis order; scale ≥ 0.
Matrix6d ScaleInformation(const Matrix6d& information, const Vector6d& scale);

// Everything the adaptive state direction decided about one scan, as the
// LiDAR-inertial odometry writes it to diagnostics.<estimator>.csv (one row
// per scan).
struct ObservabilityDiagnostics {
  Vector6d gamma = Vector6d::Zero();  // confidences, 6-axis order, [0, 1]
  std::array<bool, 6> weak{};         // γ_i < weak_confidence_threshold
  std::array<int, 6> label_counts{};  // N_i
  int num_correspondences = 0;        // correspondences analysed
  int num_labelled = 0;               // N_total
  Vector6d gelfand_eigenvalues = Vector6d::Zero();  // λ1 ≤ … ≤ λ6
  double gelfand_condition_number = 0.0;            // λ6/λ1, inf when degenerate
  Axis gelfand_weakest_axis = Axis::kX;             // dominant axis of λ1's eigenvector

  // The column names of a diagnostics row: gamma_<axis>×6, weak_<axis>×6,
  // labels_<axis>×6, num_correspondences, num_labelled,
  // gelfand_lambda_1..6, gelfand_condition, gelfand_weakest_axis.
  static std::vector<std::string> ColumnNames();
  // This scan's values in ColumnNames()'s order: flags as 0/1, counts as
  // numbers, the condition number +inf when degenerate, the weakest axis by
  // its 6-axis index (0 x … 5 yaw).
  std::vector<double> Values() const;
};

// Runs the whole analysis of one scan with validated params.
ObservabilityDiagnostics AnalyzeObservability(std::span<const PlaneCorrespondence> correspondences,
                                              const ObservabilityParams& params);

}  // namespace gauntlet::estimator
