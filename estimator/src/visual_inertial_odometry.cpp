#include "gauntlet/estimator/visual_inertial_odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Cholesky>

#include "gauntlet/core/axes.h"
#include "gauntlet/core/error.h"
#include "gauntlet/estimator/scan_registration.h"

namespace gauntlet::estimator {
namespace {

// Poses older than this are dropped: a frame's latency is milliseconds.
constexpr Timestamp kPoseHistory_ns = 500'000'000;
const double kNaN = std::numeric_limits<double>::quiet_NaN();

double Num(const ParamMap& m, const char* key) { return std::get<double>(m.at(key)); }
int Int(const ParamMap& m, const char* key) { return static_cast<int>(std::lround(Num(m, key))); }
bool Flag(const ParamMap& m, const char* key) { return std::get<bool>(m.at(key)); }

// The adjoint of X = (R, t) on right perturbations in the 6-axis order
// [ρ; φ]: X Exp(δ) = Exp'(Ad δ) X, i.e. δ in X's child frame mapped to its
// parent: [R, [t]× R; 0, R].
Matrix6d Adjoint(const Pose& X) {
  Matrix6d A = Matrix6d::Zero();
  const Eigen::Matrix3d R = X.linear();
  A.block<3, 3>(0, 0) = R;
  A.block<3, 3>(0, 3) = Skew(X.translation()) * R;
  A.block<3, 3>(3, 3) = R;
  return A;
}

Matrix6d Symmetric(const Matrix6d& m) { return 0.5 * (m + m.transpose()); }

std::vector<std::string> DiagnosticColumns() {
  std::vector<std::string> c = {"visual_status", "new_keyframe", "keyframe_id", "detected", "stereo_matched",
                                "tracked", "selected", "inliers", "reprojection_rms_px", "mean_intensity",
                                "exposure_gain", "info_eigen_min", "info_eigen_max", "innovation_chi2",
                                "inflation", "applied", "correction_m", "correction_rad", "vision_dx_m", "vision_dy_m",
                                "vision_dz_m"};
  // The information vision brings to each body axis, Λ_ii (1/m², 1/rad²).
  for (std::string_view axis : kAxisNames) c.push_back("vision_info_" + std::string(axis));
  for (const char* b : {"bias_gyro_x", "bias_gyro_y", "bias_gyro_z", "bias_accel_x", "bias_accel_y", "bias_accel_z"}) {
    c.push_back(b);
  }
  return c;
}

}  // namespace

std::vector<ParamSpec> VioParamSpecs() {
  const VioParams d;
  const visual::VisualOdometryParams& v = d.visual;
  return {
      {"camera", std::string(), 0, 0, "name of the stereo camera to use; empty takes the first stereo one"},
      {"adaptive_feature_selection", v.adaptive_feature_selection, 0, 0,
       "weight tracks by their tracking-Hessian covariance and keep the informative, well-conditioned ones"},
      {"exposure_compensation", v.exposure_compensation, 0, 0, "bring every frame's mean grey level to one value"},
      {"clahe", v.clahe, 0, 0, "contrast-limited adaptive histogram equalisation before detection and tracking"},
      {"max_features", static_cast<double>(v.max_features), 8, 2000, "landmarks a keyframe aims for"},
      {"max_selected", static_cast<double>(v.max_selected), 6, 2000, "tracks used by the pose solve at most"},
      {"min_eigenvalue", v.min_eigenvalue, 0, 1e9,
       "adaptive feature selection: least eigenvalue of a track's structure tensor, grey levels^2"},
      {"max_anisotropy", v.max_anisotropy, 1, 1e6,
       "adaptive feature selection: largest ratio of a track's structure-tensor eigenvalues"},
      {"intensity_sigma", v.intensity_sigma, 0.01, 100, "image noise in grey levels for the track covariance"},
      {"min_sigma_px", v.min_sigma_px, 0, 10, "floor of a track's position sigma, px"},
      {"keyframe_min_tracked", static_cast<double>(v.keyframe_min_tracked), 6, 2000,
       "a new keyframe when fewer landmarks than this are tracked"},
      {"fb_max_px", v.fb_max_px, 0.01, 10, "KLT forward-backward gate, px"},
      {"ransac_threshold_px", v.ransac_threshold_px, 0.1, 20, "PnP RANSAC inlier threshold, px"},
      {"min_inliers", static_cast<double>(v.min_inliers), 6, 1000, "fewer PnP inliers: the frame gives no pose"},
      {"max_innovation_chi2", d.max_innovation_chi2, 1, 1e9,
       "inflate the covariance of a visual pose whose innovation chi^2 (6 dof) exceeds this onto it"},
      {"reject_innovation_chi2", d.reject_innovation_chi2, 1, 1e12,
       "reject a visual pose whose innovation chi^2 exceeds this and start a new keyframe"},
      {"static_init_s", d.static_init_s, 0, 10, "seconds at rest at the start used to initialise the IMU biases"},
      {"degraded_after_s", d.degraded_after_s, 0.01, 1e6,
       "the estimate reads degraded when vision has not updated it for this long, s"},
  };
}

VioParams VioParamsFrom(const ParamMap& m) {
  VioParams p;
  p.camera = std::get<std::string>(m.at("camera"));
  visual::VisualOdometryParams& v = p.visual;
  v.adaptive_feature_selection = Flag(m, "adaptive_feature_selection");
  v.exposure_compensation = Flag(m, "exposure_compensation");
  v.clahe = Flag(m, "clahe");
  v.max_features = Int(m, "max_features");
  v.max_selected = Int(m, "max_selected");
  v.min_eigenvalue = Num(m, "min_eigenvalue");
  v.max_anisotropy = Num(m, "max_anisotropy");
  v.intensity_sigma = Num(m, "intensity_sigma");
  v.min_sigma_px = Num(m, "min_sigma_px");
  v.keyframe_min_tracked = Int(m, "keyframe_min_tracked");
  v.fb_max_px = Num(m, "fb_max_px");
  v.ransac_threshold_px = Num(m, "ransac_threshold_px");
  v.min_inliers = Int(m, "min_inliers");
  p.max_innovation_chi2 = Num(m, "max_innovation_chi2");
  p.reject_innovation_chi2 = Num(m, "reject_innovation_chi2");
  if (p.reject_innovation_chi2 < p.max_innovation_chi2) {
    throw InputError("reject_innovation_chi2 = " + std::to_string(p.reject_innovation_chi2) +
                     ": must be >= max_innovation_chi2 (" + std::to_string(p.max_innovation_chi2) + ")");
  }
  p.static_init_s = Num(m, "static_init_s");
  p.degraded_after_s = Num(m, "degraded_after_s");
  return p;
}

VisualInertialOdometry::VisualInertialOdometry(std::string name, const VioParams& params,
                                               const EstimatorContext& context)
    : name_(std::move(name)), params_(params), inertial_(context, params.static_init_s) {
  const auto it = std::find_if(context.cameras.begin(), context.cameras.end(), [&](const CameraCalibration& c) {
    return c.stereo() && (params_.camera.empty() || c.name == params_.camera);
  });
  if (it == context.cameras.end()) {
    std::string valid;
    for (const auto& c : context.cameras) {
      if (c.stereo()) valid += (valid.empty() ? "" : ", ") + c.name;
    }
    throw InputError("estimator " + name_ + ": camera = " + params_.camera +
                     ": needs a stereo camera; valid: " + (valid.empty() ? "(none)" : valid));
  }
  camera_ = *it;
  visual::StereoRig rig;
  rig.width = camera_.width;
  rig.height = camera_.height;
  rig.fx = camera_.fx;
  rig.fy = camera_.fy;
  rig.cx = camera_.cx;
  rig.cy = camera_.cy;
  rig.k1 = camera_.k1;
  rig.k2 = camera_.k2;
  rig.p1 = camera_.p1;
  rig.p2 = camera_.p2;
  rig.k3 = camera_.k3;
  rig.baseline_m = camera_.baseline_m;
  rig.Validate("estimators." + name_ + ".camera");
  params_.visual.Validate("estimators." + name_ + ".params");
  engine_ = std::make_unique<visual::StereoVisualOdometry>(rig, params_.visual);
  diagnostics_.columns = DiagnosticColumns();
  timing_.columns = {"photometric_s", "tracking_s", "pose_s", "keyframe_s", "fusion_s", "total_s"};
}

void VisualInertialOdometry::AddImu(const ImuSample& sample) {
  if (!inertial_.AddImu(sample)) return;
  if (inertial_.resets() != pose_resets_) {
    pose_resets_ = inertial_.resets();
    poses_.clear();
  }
  poses_.push_back({sample.t, inertial_.PredictedPose()});
  while (poses_.size() > 2 && poses_.front().t < sample.t - kPoseHistory_ns) poses_.pop_front();
}

Pose VisualInertialOdometry::PredictedPoseAt(Timestamp t) const {
  if (poses_.empty()) return inertial_.PredictedPose();
  if (t <= poses_.front().t) return poses_.front().X_WS;
  if (t >= poses_.back().t) return poses_.back().X_WS;
  const auto hi = std::lower_bound(poses_.begin(), poses_.end(), t,
                                   [](const StampedPose& p, Timestamp s) { return p.t < s; });
  const auto lo = hi - 1;
  const double u = static_cast<double>(t - lo->t) / static_cast<double>(hi->t - lo->t);
  return Interpolate(lo->X_WS, hi->X_WS, u);
}

void VisualInertialOdometry::AddImage(const CameraFrame& frame) {
  if (!inertial_.started()) return;
  if (frame.sensor == camera_.name) {
    pending_left_ = frame;
    return;
  }
  if (frame.sensor != camera_.right_name || !pending_left_ || pending_left_->t != frame.t) return;
  const CameraFrame left = std::move(*pending_left_);
  pending_left_.reset();
  if (left.channels != 1 || frame.channels != 1 || left.width != camera_.width || left.height != camera_.height ||
      frame.width != camera_.width || frame.height != camera_.height || !left.pixels || !frame.pixels) {
    throw InputError("estimator " + name_ + ": camera " + camera_.name + ": frames must be 8-bit grey " +
                     std::to_string(camera_.width) + "x" + std::to_string(camera_.height) +
                     " (sensors.camera.channels: 1)");
  }
  ProcessPair(frame.t, left, frame);
}

void VisualInertialOdometry::ProcessPair(Timestamp t, const CameraFrame& left, const CameraFrame& right) {
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::vector<double> row(diagnostics_.columns.size(), kNaN);
  const auto set = [&](const char* column, double value) {
    row[static_cast<std::size_t>(diagnostics_.Column(column))] = value;
  };
  const Pose& X_BC = camera_.X_BC;
  // 1. The IMU's prediction at the frame and its motion over the latency.
  const Pose X_WB_t = PredictedPoseAt(t);
  const Pose X_tT = X_WB_t.inverse() * inertial_.PredictedPose();
  std::optional<Pose> T_PC;
  if (X_WB_previous_frame_) T_PC = (*X_WB_previous_frame_ * X_BC).inverse() * (X_WB_t * X_BC);

  // 2. The engine.
  const visual::VisualOdometryResult r = engine_->Process(t, left.pixels->data(), right.pixels->data(), T_PC);
  const auto t1 = Clock::now();
  set("visual_status", static_cast<double>(r.status));
  set("new_keyframe", r.new_keyframe ? 1.0 : 0.0);
  set("keyframe_id", static_cast<double>(r.new_keyframe ? r.keyframe_id + 1 : r.keyframe_id));
  set("detected", r.detected);
  set("stereo_matched", r.stereo_matched);
  set("tracked", r.tracked);
  set("selected", r.selected);
  set("inliers", r.inliers);
  set("reprojection_rms_px", r.reprojection_rms_px);
  set("mean_intensity", r.mean_intensity);
  set("exposure_gain", r.exposure_gain);
  set("applied", 0.0);

  // 3. Fuse a valid measurement with the inertial prediction.
  Pose X_WB_post_t = X_WB_t;
  if (r.status == visual::VisualStatus::kOk && r.keyframe_id == keyframe_id_ && inertial_.initialised()) {
    const Matrix6d A_BC = Adjoint(X_BC);
    const Matrix6d A_Tt = Adjoint(X_tT.inverse());
    const Pose T_KB = X_BC * r.T_KC * X_BC.inverse();  // the body at t in the body at the keyframe
    set("vision_dx_m", T_KB.translation().x());
    set("vision_dy_m", T_KB.translation().y());
    set("vision_dz_m", T_KB.translation().z());
    const Pose X_meas = X_WB_keyframe_ * T_KB * X_tT;
    // Σ_B = Ad(X_BC) Σ_C Ad(X_BC)ᵀ at t, then carried over the latency.
    const Matrix6d info_C = r.information;
    const Matrix6d M = A_Tt * A_BC;
    const Matrix6d M_inv = M.inverse();
    const Matrix6d info_meas = Symmetric(M_inv.transpose() * info_C * M_inv);
    const Matrix6d cov_meas = Symmetric(M * r.covariance * M.transpose());
    set("info_eigen_min", r.information_eigenvalues(0));
    set("info_eigen_max", r.information_eigenvalues(5));
    for (int i = 0; i < 6; ++i) row[static_cast<std::size_t>(diagnostics_.Column("vision_info_x") + i)] = info_meas(i, i);
    const InertialPosePrior prior = inertial_.PosePrior();
    const Vector6d innovation = PoseMinus(X_meas, prior.X_WB);
    const Matrix6d S = Symmetric(prior.covariance + cov_meas);
    const double chi2 = innovation.dot(Eigen::LDLT<Matrix6d>(S).solve(innovation));
    set("innovation_chi2", chi2);
    // Beyond the gate the measurement's covariance is inflated until its
    // innovation sits on the gate (a Huber-like weight on the innovation):
    // a velocity error the prior is too sure of is still corrected, and a
    // far outlier moves the state by little. Beyond the rejection bound the
    // keyframe itself is suspect.
    const double inflation = std::max(1.0, chi2 / params_.max_innovation_chi2);
    set("inflation", inflation);
    if (chi2 <= params_.reject_innovation_chi2) {
      const FusedPose fused = FusePoses(prior.X_WB, prior.information, X_meas, info_meas / inflation);
      const Vector6d delta = PoseMinus(fused.X_WB, prior.X_WB);
      set("correction_m", delta.head<3>().norm());
      set("correction_rad", delta.tail<3>().norm());
      inertial_.ConditionOnPose(fused.X_WB, fused.covariance);
      pose_resets_ = inertial_.resets();
      poses_.clear();
      poses_.push_back({inertial_.time(), inertial_.PredictedPose()});
      X_WB_post_t = inertial_.PredictedPose() * X_tT.inverse();
      last_update_ = inertial_.time();
      set("applied", 1.0);
    } else if (!r.new_keyframe) {
      // The engine disagrees with the IMU beyond the gate: its keyframe is
      // no longer trusted.
      engine_->RequestKeyframe();
    }
  }
  // A new keyframe holds the estimate at its frame.
  if (r.new_keyframe) {
    keyframe_id_ = r.keyframe_id + 1;
    X_WB_keyframe_ = X_WB_post_t;
  }
  X_WB_previous_frame_ = X_WB_post_t;
  for (int i = 0; i < 3; ++i) {
    row[static_cast<std::size_t>(diagnostics_.Column("bias_gyro_x") + i)] = inertial_.bias_gyro()(i);
    row[static_cast<std::size_t>(diagnostics_.Column("bias_accel_x") + i)] = inertial_.bias_accel()(i);
  }
  const auto t2 = Clock::now();
  diagnostics_.Add(t, std::move(row));
  const auto sec = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  timing_.Add(t, {r.photometric_s, r.tracking_s, r.pose_s, r.keyframe_s, sec(t1, t2), sec(t0, t2)});
}

StateEstimate VisualInertialOdometry::Estimate() const {
  const Timestamp since = last_update_ > 0 ? last_update_ : inertial_.context().t0;
  const bool fresh = ToSeconds(inertial_.time() - since) <= params_.degraded_after_s;
  return inertial_.Estimate(fresh ? EstimatorStatus::kOk : EstimatorStatus::kDegraded);
}

}  // namespace gauntlet::estimator
