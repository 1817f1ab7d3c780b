#include "gauntlet/eval/metrics.h"

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include "gauntlet/core/error.h"

namespace gauntlet::eval {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// An associated pair as indices into the inputs (no pose copies: runs hold
// about 1e5 samples, and copying poses and covariances costs more than the
// metrics). The ground-truth index places it on the path and in a segment.
struct Match {
  std::size_t truth_index = 0;
  std::size_t estimate_index = 0;
};

// The inputs and their association, with accessors by pair index.
struct Matched {
  const GroundTruthTrajectory& truth;
  const Trajectory& estimate;
  std::vector<Match> matches;

  const Pose& Q(std::size_t k) const { return truth[matches[k].truth_index].X_WB; }
  const Pose& P(std::size_t k) const { return estimate[matches[k].estimate_index].X_WB; }
  Timestamp t(std::size_t k) const { return truth[matches[k].truth_index].t; }
};

// E = (Q_i⁻¹ Q_j)⁻¹ (P_i⁻¹ P_j), Sturm et al. (IROS 2012) Eq. (1).
Pose RelativeError(const Pose& Q_i, const Pose& Q_j, const Pose& P_i, const Pose& P_j) {
  return (Q_i.inverse() * Q_j).inverse() * (P_i.inverse() * P_j);
}

Pose RelativeError(const Matched& m, std::size_t i, std::size_t j) {
  return RelativeError(m.Q(i), m.Q(j), m.P(i), m.P(j));
}

// A run of consecutive ground-truth samples inside the window: pairs
// [pair_begin, pair_end) of the windowed pairs, and how many ground-truth
// samples it holds (the recall denominator of the robustness metric).
struct Segment {
  std::size_t pair_begin = 0;
  std::size_t pair_end = 0;
  std::size_t truth_samples = 0;
};

std::string ToText(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Throws InputError unless the timestamps of `samples` never decrease.
template <typename Sample>
void CheckSorted(const std::vector<Sample>& samples, const std::string& name) {
  for (std::size_t k = 1; k < samples.size(); ++k) {
    if (samples[k].t < samples[k - 1].t) {
      throw InputError(SourceLocation{}, name + "[" + std::to_string(k) + "].t",
                       std::to_string(samples[k].t) + " ns",
                       "timestamps must not decrease (previous sample at " +
                           std::to_string(samples[k - 1].t) + " ns)");
    }
  }
}

// Nearest-timestamp association keeping the ground-truth index; see Associate.
std::vector<Match> AssociateIndexed(const GroundTruthTrajectory& truth, const Trajectory& estimate,
                                    Timestamp tolerance_ns) {
  CheckSorted(truth, "truth");
  CheckSorted(estimate, "estimate");
  std::vector<Match> pairs;
  if (truth.empty()) return pairs;
  pairs.reserve(std::min(truth.size(), estimate.size()));
  Timestamp last_gap = 0;  // |Δt| of pairs.back()
  std::size_t j = 0;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const StateEstimate& e = estimate[i];
    if (e.status == EstimatorStatus::kNotInitialized) continue;  // carries no pose
    while (j + 1 < truth.size() && truth[j + 1].t <= e.t) ++j;
    std::size_t best = j;
    Timestamp gap = std::llabs(truth[j].t - e.t);
    if (j + 1 < truth.size() && std::llabs(truth[j + 1].t - e.t) < gap) {
      best = j + 1;
      gap = std::llabs(truth[j + 1].t - e.t);
    }
    if (gap > tolerance_ns) continue;
    if (!pairs.empty() && pairs.back().truth_index == best) {
      // One estimate per ground-truth sample: keep the closer in time.
      if (gap >= last_gap) continue;
      pairs.pop_back();
    }
    pairs.push_back({best, i});
    last_gap = gap;
  }
  return pairs;
}

// Segment id of each ground-truth sample (-1 outside the window). Samples
// inside the union of `window` that follow each other share an id.
std::vector<int> SegmentIds(const GroundTruthTrajectory& truth,
                            const std::vector<Interval>& window) {
  std::vector<int> ids(truth.size(), 0);
  if (window.empty()) return ids;
  for (std::size_t k = 0; k < window.size(); ++k) {
    if (window[k].from > window[k].to) {
      throw InputError(
          SourceLocation{}, "window[" + std::to_string(k) + "]",
          "[" + std::to_string(window[k].from) + ", " + std::to_string(window[k].to) + "] ns",
          "an interval must have from <= to");
    }
  }
  std::vector<Interval> sorted = window;
  std::sort(sorted.begin(), sorted.end(),
            [](const Interval& a, const Interval& b) { return a.from < b.from; });
  std::vector<Interval> merged;  // disjoint, increasing
  for (const Interval& iv : sorted) {
    if (!merged.empty() && iv.from <= merged.back().to) {
      merged.back().to = std::max(merged.back().to, iv.to);
    } else {
      merged.push_back(iv);
    }
  }
  std::size_t w = 0;
  int next_id = 0;
  bool previous_inside = false;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const Timestamp t = truth[k].t;
    while (w < merged.size() && merged[w].to < t) ++w;
    const bool inside = w < merged.size() && merged[w].from <= t;
    if (inside && !previous_inside) ++next_id;
    ids[k] = inside ? next_id - 1 : -1;
    previous_inside = inside;
  }
  return ids;
}

// Cumulative ground-truth path length at each sample, m.
std::vector<double> CumulativeDistance(const GroundTruthTrajectory& truth) {
  std::vector<double> cum(truth.size(), 0.0);
  for (std::size_t k = 1; k < truth.size(); ++k) {
    cum[k] = cum[k - 1] + (truth[k].X_WB.translation() - truth[k - 1].X_WB.translation()).norm();
  }
  return cum;
}

// Adds the RPE errors, divided by `per`, of the pairs (i, j) of one segment
// [begin, end) where j is the first pair with key(j) − key(i) >= delta, for
// every start i. Keys must not decrease within the segment.
template <typename Key>
void AccumulateRpe(const Matched& pairs, std::size_t begin, std::size_t end, double delta,
                   double per, Key key, double* trans_sum, double* rot_sum, std::size_t* count) {
  std::size_t j = begin;
  for (std::size_t i = begin; i < end; ++i) {
    j = std::max(j, i + 1);
    while (j < end && key(j) - key(i) < delta) ++j;
    if (j >= end) return;  // keys do not decrease: no later start finds a partner either
    const Pose E = RelativeError(pairs, i, j);
    *trans_sum += E.translation().norm() / per;
    *rot_sum += RotationAngle(E.linear()) * kRadToDeg / per;
    ++*count;
  }
}

double MeanOrNaN(double sum, std::size_t count) {
  return count == 0 ? kNaN : sum / static_cast<double>(count);
}

}  // namespace

void MetricOptions::Validate() const {
  const SourceLocation nowhere;
  if (association_tolerance_ns < 0) {
    throw InputError(nowhere, "metrics.association_tolerance_ns",
                     std::to_string(association_tolerance_ns), "must be >= 0");
  }
  if (!(rpe_delta_m > 0.0)) {
    throw InputError(nowhere, "metrics.rpe_delta_m", ToText(rpe_delta_m), "must be > 0");
  }
  if (!(rpe_delta_s > 0.0)) {
    throw InputError(nowhere, "metrics.rpe_delta_s", ToText(rpe_delta_s), "must be > 0");
  }
  if (!(kitti_start_spacing_m > 0.0)) {
    throw InputError(nowhere, "metrics.kitti_start_spacing_m", ToText(kitti_start_spacing_m),
                     "must be > 0");
  }
  for (std::size_t k = 0; k < kitti_lengths_m.size(); ++k) {
    if (!(kitti_lengths_m[k] > 0.0)) {
      throw InputError(nowhere, "metrics.kitti_lengths_m[" + std::to_string(k) + "]",
                       ToText(kitti_lengths_m[k]), "must be > 0");
    }
  }
}

std::vector<PosePair> Associate(const GroundTruthTrajectory& truth, const Trajectory& estimate,
                                Timestamp tolerance_ns) {
  const std::vector<Match> matches = AssociateIndexed(truth, estimate, tolerance_ns);
  std::vector<PosePair> pairs;
  pairs.reserve(matches.size());
  for (const Match& p : matches) {
    const StateEstimate& e = estimate[p.estimate_index];
    pairs.push_back({truth[p.truth_index].t, truth[p.truth_index].X_WB, e.X_WB, e.covariance});
  }
  return pairs;
}

Pose UmeyamaAlignment(const std::vector<Eigen::Vector3d>& p_est,
                      const std::vector<Eigen::Vector3d>& p_true) {
  if (p_est.size() != p_true.size()) {
    throw std::invalid_argument("UmeyamaAlignment: " + std::to_string(p_est.size()) +
                                " estimated positions but " + std::to_string(p_true.size()) +
                                " true positions");
  }
  if (p_est.empty()) return Pose::Identity();
  const double n = static_cast<double>(p_est.size());
  // Eqs. (34), (35): centroids.
  Eigen::Vector3d mu_x = Eigen::Vector3d::Zero();
  Eigen::Vector3d mu_y = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < p_est.size(); ++k) {
    mu_x += p_est[k];
    mu_y += p_true[k];
  }
  mu_x /= n;
  mu_y /= n;
  // Eq. (38): cross-covariance Σ_xy = 1/n Σ (y − μ_y)(x − μ_x)ᵀ.
  Eigen::Matrix3d sigma_xy = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < p_est.size(); ++k) {
    sigma_xy += (p_true[k] - mu_y) * (p_est[k] - mu_x).transpose();
  }
  sigma_xy /= n;
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(sigma_xy, Eigen::ComputeFullU | Eigen::ComputeFullV);
  // Eqs. (39), (43): S = diag(1, 1, det(U) det(V)) keeps R a proper rotation.
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) S(2, 2) = -1.0;
  // Eq. (40): R = U S Vᵀ; Eq. (41) with c = 1: t = μ_y − R μ_x.
  const Eigen::Matrix3d R = svd.matrixU() * S * svd.matrixV().transpose();
  return MakePose(R, mu_y - R * mu_x);
}

Vector6d LogSE3(const Pose& X) {
  const Eigen::Vector3d phi = LogSO3(X.linear());
  const double theta = phi.norm();
  const Eigen::Matrix3d K = Skew(phi);
  // V⁻¹ = I − ½[φ]× + c [φ]×², c = (1 − θ sin θ / (2(1 − cos θ))) / θ².
  double c = 0.0;
  if (theta < 1e-3) {
    const double t2 = theta * theta;
    c = 1.0 / 12.0 + t2 / 720.0 + t2 * t2 / 30240.0;  // Taylor series, error O(θ⁶)
  } else {
    c = (1.0 - theta * std::sin(theta) / (2.0 * (1.0 - std::cos(theta)))) / (theta * theta);
  }
  const Eigen::Matrix3d V_inv = Eigen::Matrix3d::Identity() - 0.5 * K + c * K * K;
  Vector6d xi;
  xi << V_inv * X.translation(), phi;
  return xi;
}

Pose ExpSE3(const Vector6d& xi) {
  const Eigen::Vector3d rho = xi.head<3>();
  const Eigen::Vector3d phi = xi.tail<3>();
  const double theta = phi.norm();
  const Eigen::Matrix3d K = Skew(phi);
  double a = 0.0;  // (1 − cos θ)/θ²
  double b = 0.0;  // (θ − sin θ)/θ³
  if (theta < 1e-3) {
    const double t2 = theta * theta;
    a = 0.5 - t2 / 24.0 + t2 * t2 / 720.0;
    b = 1.0 / 6.0 - t2 / 120.0 + t2 * t2 / 5040.0;
  } else {
    a = (1.0 - std::cos(theta)) / (theta * theta);
    b = (theta - std::sin(theta)) / (theta * theta * theta);
  }
  const Eigen::Matrix3d V = Eigen::Matrix3d::Identity() + a * K + b * K * K;
  return MakePose(ExpSO3(phi), V * rho);
}

double RotationAngle(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d vee(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * vee.norm(), 0.5 * (R.trace() - 1.0));
}

Pose RelativePoseError(const PosePair& i, const PosePair& j) {
  return RelativeError(i.X_WB_true, j.X_WB_true, i.X_WB_est, j.X_WB_est);
}

double RobustnessAuc(const std::vector<double>& errors, std::size_t truth_motions) {
  if (errors.empty() || truth_motions == 0) return kNaN;
  constexpr int kSteps = 19;
  std::array<double, kSteps> s_values{};
  std::array<double, kSteps> tau{};
  for (int k = 0; k < kSteps; ++k) {
    s_values[k] = 0.05 * (k + 1);
    tau[k] = std::exp(-10.0 * s_values[k]);
  }
  std::array<std::size_t, kSteps> inliers{};
  for (const double e : errors) {
    for (int k = 0; k < kSteps; ++k) {
      if (e <= tau[k]) ++inliers[k];  // a NaN error is never an inlier
    }
  }
  double auc = 0.0;
  for (int k = 0; k < kSteps; ++k) {
    const double precision = static_cast<double>(inliers[k]) / static_cast<double>(errors.size());
    const double recall = static_cast<double>(inliers[k]) / static_cast<double>(truth_motions);
    const double f1 =
        precision + recall > 0.0 ? 2.0 * precision * recall / (precision + recall) : 0.0;
    const double weight =
        std::exp(-10.0 * (s_values[k] - 0.025)) - std::exp(-10.0 * (s_values[k] + 0.025));
    auc += f1 * weight;
  }
  return auc;
}

std::map<std::string, double> ComputeMetrics(const GroundTruthTrajectory& truth,
                                             const Trajectory& estimate,
                                             const std::vector<Interval>& window,
                                             const MetricOptions& options) {
  options.Validate();
  std::map<std::string, double> m;
  for (const std::string& name : MetricNames()) m[name] = kNaN;

  // Stage 1: associate, then keep the pairs inside the window, grouped by segment.
  const std::vector<Match> all_pairs =
      AssociateIndexed(truth, estimate, options.association_tolerance_ns);
  const std::vector<int> segment_of = SegmentIds(truth, window);
  const std::vector<double> cum = CumulativeDistance(truth);

  std::vector<Segment> segments;
  for (std::size_t k = 0; k < truth.size(); ++k) {
    const int id = segment_of[k];
    if (id < 0) continue;
    if (static_cast<std::size_t>(id) >= segments.size())
      segments.resize(static_cast<std::size_t>(id) + 1);
    ++segments[id].truth_samples;
  }
  Matched pairs{truth, estimate, {}};
  pairs.matches.reserve(all_pairs.size());
  int current = -1;
  for (const Match& p : all_pairs) {
    const int id = segment_of[p.truth_index];
    if (id < 0) continue;
    if (id != current) {
      segments[id].pair_begin = pairs.matches.size();
      current = id;
    }
    pairs.matches.push_back(p);
    segments[id].pair_end = pairs.matches.size();
  }
  const std::size_t n = pairs.matches.size();
  m["pair_count"] = static_cast<double>(n);
  m["nees_count"] = 0.0;
  // One pose has no trajectory: its alignments fit it exactly, and every
  // error would read 0. Like an empty window, it gives no figures (NaN).
  if (n < 2) return m;

  // Stage 2: ATE after one Umeyama SE(3) alignment over the window.
  std::vector<Eigen::Vector3d> p_est(n);
  std::vector<Eigen::Vector3d> p_true(n);
  for (std::size_t k = 0; k < n; ++k) {
    p_est[k] = pairs.P(k).translation();
    p_true[k] = pairs.Q(k).translation();
  }
  const Pose X_align = UmeyamaAlignment(p_est, p_true);
  double ate_sq = 0.0;
  for (std::size_t k = 0; k < n; ++k) ate_sq += (p_true[k] - X_align * p_est[k]).squaredNorm();
  m["ate_rmse_m"] = std::sqrt(ate_sq / static_cast<double>(n));

  // Stage 3: origin alignment at each segment's first pair; drift and distance.
  double origin_sq = 0.0;
  double max_error = 0.0;
  double endpoint_error = 0.0;
  double distance = 0.0;
  for (const Segment& seg : segments) {
    if (seg.pair_end == seg.pair_begin) continue;
    const Pose X_origin = pairs.Q(seg.pair_begin) * pairs.P(seg.pair_begin).inverse();
    double error = 0.0;
    for (std::size_t k = seg.pair_begin; k < seg.pair_end; ++k) {
      error = (p_true[k] - X_origin * p_est[k]).norm();
      origin_sq += error * error;
      max_error = std::max(max_error, error);
    }
    endpoint_error += error;  // error of the segment's last pair
    distance += cum[pairs.matches[seg.pair_end - 1].truth_index] -
                cum[pairs.matches[seg.pair_begin].truth_index];
  }
  m["ate_origin_rmse_m"] = std::sqrt(origin_sq / static_cast<double>(n));
  m["max_position_error_m"] = max_error;
  m["endpoint_error_m"] = endpoint_error;
  m["distance_m"] = distance;
  m["endpoint_drift_pct"] = distance < 1e-6 ? kNaN : 100.0 * endpoint_error / distance;

  // Stage 4: RPE over Δ metres of ground-truth path and over Δ seconds.
  const auto path_at = [&](std::size_t k) { return cum[pairs.matches[k].truth_index]; };
  // Time keys in ns (exact in a double below 2^53 ns, 104 days) so that a 1 s
  // spacing of 200 Hz samples is found exactly, without rounding of seconds.
  const auto time_at = [&](std::size_t k) { return static_cast<double>(pairs.t(k)); };
  double trans_sum = 0.0, rot_sum = 0.0;
  std::size_t count = 0;
  for (const Segment& seg : segments) {
    AccumulateRpe(pairs, seg.pair_begin, seg.pair_end, options.rpe_delta_m, options.rpe_delta_m,
                  path_at, &trans_sum, &rot_sum, &count);
  }
  m["rpe_trans_m_per_m"] = MeanOrNaN(trans_sum, count);
  m["rpe_rot_deg_per_m"] = MeanOrNaN(rot_sum, count);
  trans_sum = rot_sum = 0.0;
  count = 0;
  for (const Segment& seg : segments) {
    AccumulateRpe(pairs, seg.pair_begin, seg.pair_end, options.rpe_delta_s * 1e9,
                  options.rpe_delta_s, time_at, &trans_sum, &rot_sum, &count);
  }
  m["rpe_trans_m_per_s"] = MeanOrNaN(trans_sum, count);
  m["rpe_rot_deg_per_s"] = MeanOrNaN(rot_sum, count);

  // Stage 5: KITTI segment drift (Geiger et al., CVPR 2012, odometry devkit):
  // a start every kitti_start_spacing_m of path, each length L ends at the first
  // pair at least L further along; errors normalised by L. One moving end
  // pointer per length keeps this O(n · lengths).
  double kitti_t = 0.0, kitti_r = 0.0;
  std::size_t kitti_count = 0;
  const std::vector<double>& lengths = options.kitti_lengths_m;
  for (const Segment& seg : segments) {
    std::vector<std::size_t> end(lengths.size(), seg.pair_begin);
    double next_start = -std::numeric_limits<double>::infinity();
    for (std::size_t i = seg.pair_begin; i < seg.pair_end; ++i) {
      if (path_at(i) < next_start) continue;
      next_start = path_at(i) + options.kitti_start_spacing_m;
      for (std::size_t l = 0; l < lengths.size(); ++l) {
        std::size_t& j = end[l];
        j = std::max(j, i + 1);
        while (j < seg.pair_end && path_at(j) - path_at(i) < lengths[l]) ++j;
        if (j >= seg.pair_end) continue;
        const Pose E = RelativeError(pairs, i, j);
        kitti_t += E.translation().norm() / lengths[l];
        kitti_r += RotationAngle(E.linear()) / lengths[l];
        ++kitti_count;
      }
    }
  }
  m["kitti_trans_pct"] = kitti_count == 0 ? kNaN : 100.0 * kitti_t / kitti_count;
  m["kitti_rot_deg_per_100m"] = kitti_count == 0 ? kNaN : 100.0 * kRadToDeg * kitti_r / kitti_count;

  // Stage 6: SubT-MRS robustness from frame-to-frame RPE (Δ = 1 frame).
  std::vector<double> trans_errors;
  std::vector<double> rot_errors;
  trans_errors.reserve(n);
  rot_errors.reserve(n);
  std::size_t truth_motions = 0;
  for (const Segment& seg : segments) {
    if (seg.truth_samples > 1) truth_motions += seg.truth_samples - 1;
    for (std::size_t k = seg.pair_begin + 1; k < seg.pair_end; ++k) {
      const Pose E = RelativeError(pairs, k - 1, k);
      trans_errors.push_back(E.translation().norm());
      rot_errors.push_back(RotationAngle(E.linear()));
    }
  }
  m["robustness_rp"] = RobustnessAuc(trans_errors, truth_motions);
  m["robustness_rr"] = RobustnessAuc(rot_errors, truth_motions);

  // Stage 7: NEES in the estimators' pose error (StateEstimate::covariance):
  // e = [R_estᵀ (p_true − p_est); Log(R_estᵀ R_true)], the perturbation
  // p_true = p_est + R_est ρ, R_true = R_est Exp(φ).
  double nees_sum = 0.0;
  std::size_t nees_count = 0;
  for (std::size_t k = 0; k < n; ++k) {
    const std::optional<Matrix6d>& covariance =
        estimate[pairs.matches[k].estimate_index].covariance;
    // A covariance with a NaN or infinite entry carries no information (and
    // Eigen's LLT does not report NaN as a failure).
    if (!covariance || !covariance->allFinite()) continue;
    const Eigen::LLT<Matrix6d> llt(*covariance);
    if (llt.info() != Eigen::Success) continue;  // not positive definite: no information
    const Pose& P = pairs.P(k);
    const Pose& Q = pairs.Q(k);
    Vector6d e;
    e.head<3>() = P.linear().transpose() * (Q.translation() - P.translation());
    e.tail<3>() = LogSO3(P.linear().transpose() * Q.linear());
    nees_sum += e.dot(llt.solve(e));
    ++nees_count;
  }
  m["nees"] = MeanOrNaN(nees_sum, nees_count);
  m["nees_count"] = static_cast<double>(nees_count);
  return m;
}

const std::map<std::string, std::string>& MetricDefinitions() {
  static const std::map<std::string, std::string> kDefinitions = {
      {"pair_count",
       "Number of estimated poses associated with a ground-truth pose within the association "
       "tolerance and inside the window (estimates not yet initialised are not counted)."},
      {"distance_m",
       "Ground-truth path length, m, between the first and the last associated pose of the window "
       "(summed over its segments)."},
      {"ate_rmse_m",
       "RMSE, m, of position error after the least-squares SE(3) alignment (rotation and "
       "translation, no scale; Umeyama 1991) of the window's estimated positions to the true "
       "ones."},
      {"ate_origin_rmse_m",
       "RMSE, m, of position error after aligning the first estimated pose of the window to the "
       "true one, X_align = X_true0 * X_est0^-1 (drift accumulated inside the window)."},
      {"max_position_error_m",
       "Largest position error, m, inside the window after origin alignment at the window's first "
       "pose."},
      {"endpoint_error_m",
       "Position error, m, of the window's last associated pose after origin alignment at its "
       "first (summed over the window's segments)."},
      {"endpoint_drift_pct",
       "End-point error as a percentage of the ground-truth distance travelled in the window, %; "
       "not computed below 1e-6 m of distance."},
      {"rpe_trans_m_per_m",
       "Mean translation norm of the relative pose error E = (Q_i^-1 Q_j)^-1 (P_i^-1 P_j) "
       "(Q true, P estimated) divided by the spacing Delta = rpe_delta_m (default 1 m), taking "
       "every associated pose as a start i and as j the first pose at least Delta of "
       "ground-truth path later, m/m."},
      {"rpe_rot_deg_per_m",
       "Mean rotation angle of the relative pose error over the same pairs spaced by "
       "rpe_delta_m (default 1 m) of ground-truth path, divided by that spacing, deg/m."},
      {"rpe_trans_m_per_s",
       "Mean translation norm of the relative pose error over pairs spaced by at least "
       "rpe_delta_s (default 1 s), one per start pose, divided by that spacing, m/s."},
      {"rpe_rot_deg_per_s",
       "Mean rotation angle of the relative pose error over pairs spaced by at least "
       "rpe_delta_s (default 1 s), divided by that spacing, deg/s."},
      {"kitti_trans_pct",
       "KITTI-style drift: mean translation norm of the relative pose error over segments of "
       "100, 200, ..., 800 m of ground-truth path (kitti_lengths_m), one start per metre of path "
       "(kitti_start_spacing_m), as a percentage of the segment length, %; not computed when no "
       "segment fits in the window."},
      {"kitti_rot_deg_per_100m",
       "KITTI-style drift: mean rotation angle of the relative pose error over the same 100-800 m "
       "segments, per 100 m of segment length, deg/100m."},
      {"robustness_rp",
       "SubT-MRS position robustness R_p: area under the F1 curve of frame-to-frame translation "
       "errors in metres over thresholds tau = exp(-10 s), s = 0.05..0.95, with recall against the "
       "ground-truth frame-to-frame motions in the window; unitless, at most "
       "exp(-0.25) - exp(-9.75) = 0.7787."},
      {"robustness_rr",
       "SubT-MRS rotation robustness R_r: the same area under the F1 curve for frame-to-frame "
       "rotation errors in radians (the SI unit, like the metres of R_p, so both sweep the same "
       "thresholds over the same dimensionless numbers); unitless, at most 0.7787."},
      {"nees",
       "Mean normalised estimation error squared e^T Sigma^-1 e over the poses that report a "
       "positive-definite covariance, e = [R_est^T (p_true - p_est); Log(R_est^T R_true)] in the order "
       "[x y z roll pitch yaw] of the body frame; 6 for a consistent estimator, unitless."},
      {"nees_count",
       "Number of associated poses in the window whose positive-definite covariance entered the "
       "NEES."},
  };
  return kDefinitions;
}

std::vector<std::string> MetricNames() {
  return {"pair_count",
          "distance_m",
          "ate_rmse_m",
          "ate_origin_rmse_m",
          "max_position_error_m",
          "endpoint_error_m",
          "endpoint_drift_pct",
          "rpe_trans_m_per_m",
          "rpe_rot_deg_per_m",
          "rpe_trans_m_per_s",
          "rpe_rot_deg_per_s",
          "kitti_trans_pct",
          "kitti_rot_deg_per_100m",
          "robustness_rp",
          "robustness_rr",
          "nees",
          "nees_count"};
}

}  // namespace gauntlet::eval
