#include "gauntlet/estimator/lidar_observability.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>

#include <Eigen/Eigenvalues>

namespace gauntlet::estimator {
namespace {

// A spread at or below this many ulps of the coordinates' magnitude is
// round-off of the centroid, not geometry: the points coincide.
constexpr double kCoincidentUlps = 64.0;

// J_i = [n; (p × n)/L], the Jacobian of the point-to-plane residual
// n · (R p + t − q) with respect to [δt; δθ] at the identity, 6-axis order.
Vector6d PlaneJacobian(const PlaneCorrespondence& c, double moment_scale_m) {
  Vector6d J;
  J.head<3>() = c.n_B;
  J.tail<3>() = c.p_SP_B.cross(c.n_B) / moment_scale_m;
  return J;
}

}  // namespace

std::string_view ToString(NeighbourhoodStatus status) {
  switch (status) {
    case NeighbourhoodStatus::kOk: return "ok";
    case NeighbourhoodStatus::kTooFewPoints: return "too_few_points";
    case NeighbourhoodStatus::kCoincident: return "coincident";
    case NeighbourhoodStatus::kNonFinite: return "non_finite";
  }
  return "unknown";
}

FeatureWeights PcaWeights(std::span<const Eigen::Vector3d> points) {
  FeatureWeights out;
  out.num_points = static_cast<int>(points.size());
  if (points.size() < 3) {
    out.status = NeighbourhoodStatus::kTooFewPoints;
    return out;
  }

  // Two passes: the centroid, then the covariance about it.
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  double magnitude = 0.0;  // largest |coordinate|, m
  for (const Eigen::Vector3d& q : points) {
    if (!q.allFinite()) {
      out.status = NeighbourhoodStatus::kNonFinite;
      return out;
    }
    centroid += q;
    magnitude = std::max(magnitude, q.cwiseAbs().maxCoeff());
  }
  centroid /= static_cast<double>(points.size());
  out.centroid = centroid;

  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  double spread = 0.0;  // largest distance from the centroid, m
  for (const Eigen::Vector3d& q : points) {
    const Eigen::Vector3d d = q - centroid;
    covariance += d * d.transpose();
    spread = std::max(spread, d.norm());
  }
  covariance /= static_cast<double>(points.size());

  if (spread <= kCoincidentUlps * std::numeric_limits<double>::epsilon() * magnitude) {
    out.status = NeighbourhoodStatus::kCoincident;
    return out;
  }

  // Eigen returns ascending eigenvalues: σ3 = λ(0), σ1 = λ(2). Round-off can
  // leave a zero eigenvalue slightly negative.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(covariance);
  const Eigen::Vector3d lambda = eig.eigenvalues().cwiseMax(0.0);
  const double s1 = lambda(2), s2 = lambda(1), s3 = lambda(0);
  const double mu = s1 + s2 + s3;
  if (!(s1 > 0.0)) {
    out.status = NeighbourhoodStatus::kCoincident;
    return out;
  }

  out.status = NeighbourhoodStatus::kOk;
  out.eigenvalues = Eigen::Vector3d(s1, s2, s3);
  out.w_line = (s1 - s2) / mu;
  out.w_plane = (s2 - s3) / mu;
  out.w_point = s3 / mu;
  out.planarity = (s2 - s3) / s1;
  out.normal = eig.eigenvectors().col(0).normalized();
  out.line_direction = eig.eigenvectors().col(2).normalized();
  return out;
}

PlaneCorrespondence MakePlaneCorrespondence(const Pose& X_WB_init,
                                            const Eigen::Vector3d& p_BS_B,
                                            const Eigen::Vector3d& p_WP_W,
                                            const Eigen::Vector3d& n_W, double planarity) {
  const Eigen::Matrix3d R_BW = X_WB_init.linear().transpose();
  PlaneCorrespondence c;
  // Subtract in the world first: the difference is small even 1 km out.
  c.p_SP_B = R_BW * (p_WP_W - X_WB_init.translation()) - p_BS_B;
  c.n_B = R_BW * n_W;
  c.planarity = planarity;
  return c;
}

void ObservabilityParams::Validate(const SourceLocation& where, std::string_view path) const {
  CheckField(std::isfinite(moment_scale_m) && moment_scale_m > 0.0, where, path, "moment_scale_m",
        moment_scale_m, "must be a finite length > 0 m");
  CheckField(weak_confidence_threshold >= 0.0 && weak_confidence_threshold <= 1.0, where, path,
        "weak_confidence_threshold", weak_confidence_threshold, "must be in [0, 1]");
  CheckField(std::isfinite(max_condition) && max_condition >= 0.0, where, path, "max_condition", max_condition,
        "must be a finite number >= 0 (0: confidences alone)");
}

Vector6d ObservabilityVector(const PlaneCorrespondence& c, double moment_scale_m) {
  // Supplementary "Observability Estimation": Obs_i = a_2D² [|C·X| |C·Y| |C·Z|
  // |n·X| |n·Y| |n·Z|], rotation first; stored translation first. With X, Y,
  // Z the body axes, the dot products are the body-frame components.
  const double a2 = c.planarity * c.planarity;
  return a2 * PlaneJacobian(c, moment_scale_m).cwiseAbs();
}

Axis DominantAxis(const Vector6d& v) {
  int best = 0;
  for (int i = 1; i < 6; ++i) {
    if (v(i) > v(best)) best = i;
  }
  return static_cast<Axis>(best);
}

std::string_view ToString(LabelVote vote) {
  switch (vote) {
    case LabelVote::kSixWay: return "six_way";
    case LabelVote::kPerGroup: return "per_group";
    case LabelVote::kSoft: return "soft";
  }
  return "unknown";
}

DirectionConfidence ConfidenceFromCounts(const std::array<int, 6>& label_counts, LabelVote vote) {
  DirectionConfidence out;
  out.label_counts = label_counts;
  // "Adaptive State Direction": γ_i = |O| N_i / N_total over the axes O that
  // share the votes, clamped so an axis with more than its uniform share
  // still reads 1.
  const auto share = [&](int first, int count) {
    int total = 0;
    for (int i = first; i < first + count; ++i) total += label_counts[static_cast<std::size_t>(i)];
    if (total <= 0) return 0;
    for (int i = first; i < first + count; ++i) {
      const double g = static_cast<double>(count) * label_counts[static_cast<std::size_t>(i)] / total;
      out.gamma(i) = std::clamp(g, 0.0, 1.0);
    }
    return total;
  };
  if (vote == LabelVote::kSixWay) {
    out.num_labelled = share(0, 6);
  } else {
    out.num_labelled = std::max(share(0, 3), share(3, 3));
  }
  return out;
}

DirectionConfidence ComputeDirectionConfidence(std::span<const PlaneCorrespondence> correspondences,
                                               double moment_scale_m, LabelVote vote) {
  std::array<int, 6> counts{};
  Vector6d soft = Vector6d::Zero();
  int labelled = 0;
  for (const PlaneCorrespondence& c : correspondences) {
    const Vector6d obs = ObservabilityVector(c, moment_scale_m);
    if (!(obs.maxCoeff() > 0.0)) continue;  // no planarity, no label
    ++labelled;
    if (vote == LabelVote::kSixWay) {
      ++counts[static_cast<std::size_t>(Index(DominantAxis(obs)))];
      continue;
    }
    for (int first : {0, 3}) {
      const Eigen::Vector3d group = obs.segment<3>(first);
      // A normal through the sensor has no moment and constrains no rotation.
      if (!(group.maxCoeff() > 0.0)) continue;
      if (vote == LabelVote::kSoft) {
        soft.segment<3>(first) += group.cwiseAbs2() / group.squaredNorm();
      } else {
        Vector6d only = Vector6d::Zero();
        only.segment<3>(first) = group;
        ++counts[static_cast<std::size_t>(Index(DominantAxis(only)))];
      }
    }
  }
  DirectionConfidence out;
  if (vote == LabelVote::kSoft) {
    // γ from the fractional votes, as ConfidenceFromCounts does from counts.
    for (int first : {0, 3}) {
      const double total = soft.segment<3>(first).sum();
      if (!(total > 0.0)) continue;
      for (int i = first; i < first + 3; ++i) out.gamma(i) = std::clamp(3.0 * soft(i) / total, 0.0, 1.0);
    }
    for (int i = 0; i < 6; ++i) counts[static_cast<std::size_t>(i)] = static_cast<int>(std::lround(soft(i)));
    out.label_counts = counts;
  } else {
    out = ConfidenceFromCounts(counts, vote);
  }
  out.num_labelled = labelled;
  return out;
}

Axis AlignmentRisk::WeakestAxis() const {
  return DominantAxis(WeakestDirection().cwiseAbs());
}

AlignmentRisk ComputeAlignmentRisk(std::span<const PlaneCorrespondence> correspondences,
                                   double moment_scale_m) {
  AlignmentRisk out;
  // Supplementary "Predicting Alignment Risk": C = Σ [p×n; n][p×n; n]ᵀ,
  // assembled here in the 6-axis order [n; p×n].
  for (const PlaneCorrespondence& c : correspondences) {
    const Vector6d J = PlaneJacobian(c, moment_scale_m);
    out.information.noalias() += J * J.transpose();
  }

  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(out.information);
  out.eigenvalues = eig.eigenvalues();
  out.eigenvectors = eig.eigenvectors();
  const double lo = out.eigenvalues(0), hi = out.eigenvalues(5);
  // An eigenvalue at the round-off level of the largest is a null direction.
  const double floor = 64.0 * std::numeric_limits<double>::epsilon() * hi;
  out.condition_number = (hi > 0.0 && lo > floor) ? hi / lo
                                                  : std::numeric_limits<double>::infinity();
  return out;
}

std::array<bool, 6> WeakDirections(const AlignmentRisk& risk, double max_condition) {
  std::array<bool, 6> weak{};
  const double strongest = risk.eigenvalues(5);
  for (int k = 0; k < 5; ++k) {  // ascending: the weak ones come first
    if (!(strongest > max_condition * risk.eigenvalues(k))) break;
    int axis = 0;
    risk.eigenvectors.col(k).cwiseAbs().maxCoeff(&axis);
    weak[static_cast<std::size_t>(axis)] = true;
  }
  return weak;
}

std::array<bool, 6> FlagWeakAxes(const Vector6d& gamma, double threshold) {
  std::array<bool, 6> weak{};
  for (int i = 0; i < 6; ++i) weak[static_cast<std::size_t>(i)] = gamma(i) < threshold;
  return weak;
}

InformationSplit SplitInformation(const Vector6d& gamma) {
  InformationSplit out;
  out.lidar = gamma.cwiseMax(0.0).cwiseMin(1.0);
  out.prior = Vector6d::Ones() - out.lidar;
  return out;
}

Matrix6d ScaleInformation(const Matrix6d& information, const Vector6d& scale) {
  const Vector6d d = scale.cwiseMax(0.0).cwiseSqrt();
  return d.asDiagonal() * information * d.asDiagonal();
}

std::vector<std::string> ObservabilityDiagnostics::ColumnNames() {
  std::vector<std::string> out;
  for (std::string_view prefix : {"gamma_", "weak_", "labels_"}) {
    for (std::string_view axis : kAxisNames) out.push_back(std::string(prefix) + std::string(axis));
  }
  out.push_back("num_correspondences");
  out.push_back("num_labelled");
  for (int k = 1; k <= 6; ++k) out.push_back("gelfand_lambda_" + std::to_string(k));
  out.push_back("gelfand_condition");
  out.push_back("gelfand_weakest_axis");
  return out;
}

std::vector<double> ObservabilityDiagnostics::Values() const {
  std::vector<double> out;
  out.reserve(28);
  for (int i = 0; i < 6; ++i) out.push_back(gamma(i));
  for (bool w : weak) out.push_back(w ? 1.0 : 0.0);
  for (int n : label_counts) out.push_back(n);
  out.push_back(num_correspondences);
  out.push_back(num_labelled);
  for (int k = 0; k < 6; ++k) out.push_back(gelfand_eigenvalues(k));
  out.push_back(gelfand_condition_number);
  out.push_back(Index(gelfand_weakest_axis));
  return out;
}

ObservabilityDiagnostics AnalyzeObservability(std::span<const PlaneCorrespondence> correspondences,
                                              const ObservabilityParams& params) {
  const DirectionConfidence confidence =
      ComputeDirectionConfidence(correspondences, params.moment_scale_m, params.vote);
  const AlignmentRisk risk = ComputeAlignmentRisk(correspondences, params.moment_scale_m);

  ObservabilityDiagnostics out;
  out.gamma = confidence.gamma;
  out.weak = FlagWeakAxes(confidence.gamma, params.weak_confidence_threshold);
  if (params.max_condition > 0.0) {
    const std::array<bool, 6> at_risk = WeakDirections(risk, params.max_condition);
    for (std::size_t i = 0; i < 6; ++i) out.weak[i] = out.weak[i] && at_risk[i];
  }
  out.label_counts = confidence.label_counts;
  out.num_correspondences = static_cast<int>(correspondences.size());
  out.num_labelled = confidence.num_labelled;
  out.gelfand_eigenvalues = risk.eigenvalues;
  out.gelfand_condition_number = risk.condition_number;
  out.gelfand_weakest_axis = risk.WeakestAxis();
  return out;
}

}  // namespace gauntlet::estimator
