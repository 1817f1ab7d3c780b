#include "gauntlet/estimator/visual_tracker.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <utility>

#include <Eigen/Cholesky>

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
// [ρ; φ]: X Exp(δ) X⁻¹ = Exp(Ad δ), Ad = [R, [t]× R; 0, R].
Matrix6d Adjoint(const Pose& X) {
  Matrix6d A = Matrix6d::Zero();
  const Eigen::Matrix3d R = X.linear();
  A.block<3, 3>(0, 0) = R;
  A.block<3, 3>(0, 3) = Skew(X.translation()) * R;
  A.block<3, 3>(3, 3) = R;
  return A;
}

Matrix6d Symmetric(const Matrix6d& m) { return 0.5 * (m + m.transpose()); }

}  // namespace

std::vector<ParamSpec> VisualTrackerParamSpecs() {
  const VisualTrackerParams d;
  const visual::VisualOdometryParams& v = d.visual;
  return {
      {"camera", std::string(), 0, 0, "name of the stereo camera to use; empty takes the first stereo one"},
      {"exposure_compensation", v.exposure_compensation, 0, 0, "bring every frame's mean grey level to one value"},
      {"clahe", v.clahe, 0, 0, "contrast-limited adaptive histogram equalisation before detection and tracking"},
      {"max_features", static_cast<double>(v.max_features), 8, 2000, "landmarks a keyframe aims for", {}, true},
      {"max_selected", static_cast<double>(v.max_selected), 6, 2000, "tracks used by the pose solve at most", {}, true},
      {"min_eigenvalue", v.min_eigenvalue, 0, 1e9,
       "adaptive feature selection: least eigenvalue of a track's structure tensor, grey levels^2"},
      {"max_anisotropy", v.max_anisotropy, 1, 1e6,
       "adaptive feature selection: largest ratio of a track's structure-tensor eigenvalues"},
      {"intensity_sigma", v.intensity_sigma, 0.01, 100, "image noise in grey levels for the track covariance"},
      {"min_sigma_px", v.min_sigma_px, 0, 10, "floor of a track's position sigma, px"},
      {"disparity_sigma_px", v.disparity_sigma_px, 0.01, 10, "sigma of a stereo disparity, px (landmark depth)"},
      {"keyframe_min_tracked", static_cast<double>(v.keyframe_min_tracked), 6, 2000,
       "a new keyframe when fewer landmarks than this are tracked", {}, true, "min_inliers"},
      {"fb_max_px", v.fb_max_px, 0.01, 10, "KLT forward-backward gate, px"},
      {"ransac_threshold_px", v.ransac_threshold_px, 0.1, 20, "PnP RANSAC inlier threshold, px"},
      {"min_inliers", static_cast<double>(v.min_inliers), 6, 1000, "fewer PnP inliers: the frame gives no pose", {}, true},
      {"max_innovation_chi2", d.max_innovation_chi2, 1, 1e9,
       "inflate the covariance of a visual pose whose innovation chi^2 (6 dof) exceeds this onto it"},
      {"reject_innovation_chi2", d.reject_innovation_chi2, 1, 1e12,
       "reject a visual pose whose innovation chi^2 exceeds this and start a new keyframe", {}, false,
       "max_innovation_chi2"},
  };
}

VisualTrackerParams VisualTrackerParamsFrom(const ParamMap& m) {
  VisualTrackerParams p;
  p.camera = std::get<std::string>(m.at("camera"));
  visual::VisualOdometryParams& v = p.visual;
  v.exposure_compensation = Flag(m, "exposure_compensation");
  v.clahe = Flag(m, "clahe");
  v.max_features = Int(m, "max_features");
  v.max_selected = Int(m, "max_selected");
  v.min_eigenvalue = Num(m, "min_eigenvalue");
  v.max_anisotropy = Num(m, "max_anisotropy");
  v.intensity_sigma = Num(m, "intensity_sigma");
  v.min_sigma_px = Num(m, "min_sigma_px");
  v.disparity_sigma_px = Num(m, "disparity_sigma_px");
  v.keyframe_min_tracked = Int(m, "keyframe_min_tracked");
  v.fb_max_px = Num(m, "fb_max_px");
  v.ransac_threshold_px = Num(m, "ransac_threshold_px");
  v.min_inliers = Int(m, "min_inliers");
  p.max_innovation_chi2 = Num(m, "max_innovation_chi2");
  p.reject_innovation_chi2 = Num(m, "reject_innovation_chi2");
  if (p.reject_innovation_chi2 < p.max_innovation_chi2) {
    throw InputError("reject_innovation_chi2 = " + FormatNumber(p.reject_innovation_chi2) +
                     ": must be >= max_innovation_chi2 (" + FormatNumber(p.max_innovation_chi2) + ")");
  }
  return p;
}

VisualTracker::VisualTracker(const std::string& estimator, const VisualTrackerParams& params,
                             const EstimatorContext& context)
    : estimator_(estimator), params_(params) {
  const auto it = std::find_if(context.cameras.begin(), context.cameras.end(), [&](const CameraCalibration& c) {
    return c.stereo() && (params_.camera.empty() || c.name == params_.camera);
  });
  if (it == context.cameras.end()) {
    std::string valid;
    for (const auto& c : context.cameras) {
      if (c.stereo()) valid += (valid.empty() ? "" : ", ") + c.name;
    }
    throw InputError("estimator " + estimator_ + ": camera = " + params_.camera +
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
  rig.Validate("estimators." + estimator_ + ".camera");
  params_.visual.Validate("estimators." + estimator_ + ".params");
  engine_ = std::make_unique<visual::StereoVisualOdometry>(rig, params_.visual);
}

VisualTracker::~VisualTracker() = default;

void VisualTracker::Restart(const InertialFilter& filter) {
  pose_resets_ = filter.resets();
  poses_.clear();
  poses_.push_back({filter.time(), filter.PredictedPose()});
}

void VisualTracker::Shift(const InertialFilter& filter, const Pose& correction) {
  for (StampedPose& p : poses_) p.X_WS = correction * p.X_WS;
  pose_resets_ = filter.resets();
  if (poses_.empty() || poses_.back().t < filter.time()) poses_.push_back({filter.time(), filter.PredictedPose()});
  poses_.back().X_WS = filter.PredictedPose();
}

void VisualTracker::FollowImu(const InertialFilter& filter) {
  if (filter.resets() != pose_resets_) {
    Restart(filter);
    return;
  }
  poses_.push_back({filter.time(), filter.PredictedPose()});
  while (poses_.size() > 2 && poses_.front().t < filter.time() - kPoseHistory_ns) poses_.pop_front();
}

Pose VisualTracker::PredictedPoseAt(Timestamp t) const {
  if (t <= poses_.front().t) return poses_.front().X_WS;
  if (t >= poses_.back().t) return poses_.back().X_WS;
  const auto hi = std::lower_bound(poses_.begin(), poses_.end(), t,
                                   [](const StampedPose& p, Timestamp s) { return p.t < s; });
  const auto lo = hi - 1;
  const double u = static_cast<double>(t - lo->t) / static_cast<double>(hi->t - lo->t);
  return Interpolate(lo->X_WS, hi->X_WS, u);
}

std::optional<VisualUpdate> VisualTracker::AddImage(const CameraFrame& frame, const InertialFilter& filter) {
  if (!filter.started() || poses_.empty()) return std::nullopt;
  if (frame.sensor == camera_.name) {
    pending_left_ = frame;
    return std::nullopt;
  }
  if (frame.sensor != camera_.right_name || !pending_left_ || pending_left_->t != frame.t) return std::nullopt;
  const CameraFrame left = std::move(*pending_left_);
  pending_left_.reset();
  for (const CameraFrame* f : {&left, &frame}) {
    if (f->channels != 1 || f->width != camera_.width || f->height != camera_.height || !f->pixels ||
        f->pixels->size() != static_cast<std::size_t>(camera_.width * camera_.height)) {
      throw InputError("estimator " + estimator_ + ": camera " + f->sensor + ": frames must be 8-bit grey " +
                       std::to_string(camera_.width) + "x" + std::to_string(camera_.height) +
                       " (sensors.camera.channels: 1)");
    }
  }
  VisualUpdate u;
  u.t = frame.t;
  const Pose& X_BC = camera_.X_BC;
  // 1. The IMU's prediction at the frame and its motion over the latency.
  u.X_WB_t = PredictedPoseAt(u.t);
  u.X_tT = u.X_WB_t.inverse() * filter.PredictedPose();
  std::optional<Pose> T_PC;
  if (X_WB_previous_frame_) T_PC = (*X_WB_previous_frame_ * X_BC).inverse() * (u.X_WB_t * X_BC);
  // 2. The engine.
  const auto t0 = std::chrono::steady_clock::now();
  u.engine = engine_->Process(u.t, left.pixels->data(), frame.pixels->data(), T_PC);
  u.engine_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  const visual::VisualOdometryResult& r = u.engine;
  if (r.status != visual::VisualStatus::kOk || r.keyframe_id != keyframe_id_ || !filter.initialised()) return u;
  // 3. The measurement at the filter's time, its information in the body
  // frame (Σ_B = M Σ_C Mᵀ, M = Ad(X_tT⁻¹) Ad(X_BC)), and its weight.
  u.measured = true;
  u.T_KB = X_BC * r.T_KC * X_BC.inverse();
  u.X_WB = X_WB_keyframe_ * u.T_KB * u.X_tT;
  const Matrix6d M = Adjoint(u.X_tT.inverse()) * Adjoint(X_BC);
  const Matrix6d M_inv = M.inverse();
  const Matrix6d information = Symmetric(M_inv.transpose() * r.information * M_inv);
  const Matrix6d covariance = Symmetric(M * r.covariance * M.transpose());
  const InertialPosePrior prior = filter.PosePrior();
  u.prior_information = prior.information.diagonal();
  const Vector6d innovation = PoseMinus(u.X_WB, prior.X_WB);
  u.chi2 = innovation.dot(Eigen::LDLT<Matrix6d>(Symmetric(prior.covariance + covariance)).solve(innovation));
  u.inflation = std::max(1.0, u.chi2 / params_.max_innovation_chi2);
  u.information = information / u.inflation;
  // A χ² that is not a number (a broken covariance) is no measurement.
  u.rejected = !(u.chi2 <= params_.reject_innovation_chi2);
  return u;
}

void VisualTracker::Apply(VisualUpdate& u, InertialFilter& filter) {
  if (!u.measured || u.rejected) return;
  const InertialPosePrior prior = filter.PosePrior();
  const FusedPose fused = FusePoses(prior.X_WB, prior.information, u.X_WB, u.information);
  u.correction = PoseMinus(fused.X_WB, prior.X_WB);
  filter.ConditionOnPose(fused.X_WB, fused.covariance);
  Shift(filter, filter.PredictedPose() * prior.X_WB.inverse());
  u.applied = true;
}

void VisualTracker::Finish(const VisualUpdate& u, const InertialFilter& filter) {
  // The estimate at the frame: after an update, the filter's pose carried
  // back over the latency; else the prediction.
  const Pose X_WB_t = u.applied ? filter.PredictedPose() * u.X_tT.inverse() : u.X_WB_t;
  if (u.rejected && !u.engine.new_keyframe) engine_->RequestKeyframe();  // its keyframe is suspect
  if (u.engine.new_keyframe) {
    keyframe_id_ = u.engine.keyframe_id + 1;
    X_WB_keyframe_ = X_WB_t;
  }
  X_WB_previous_frame_ = X_WB_t;
}

std::vector<std::string> VisualTracker::ColumnNames() {
  std::vector<std::string> c = {"visual_status", "new_keyframe", "keyframe_id", "detected", "stereo_matched",
                                "tracked", "selected", "inliers", "reprojection_rms_px", "mean_intensity",
                                "exposure_gain", "info_eigen_min", "info_eigen_max", "innovation_chi2",
                                "inflation", "applied", "correction_m", "correction_rad", "vision_dx_m",
                                "vision_dy_m", "vision_dz_m"};
  // The information vision brings to each body axis, Λ_ii (1/m², 1/rad²),
  // after inflation, and the inertial prior's at the same update.
  for (std::string_view axis : kAxisNames) c.push_back("vision_info_" + std::string(axis));
  for (std::string_view axis : kAxisNames) c.push_back("prior_info_" + std::string(axis));
  return c;
}

std::vector<double> VisualTracker::Values(const VisualUpdate& u) {
  const visual::VisualOdometryResult& r = u.engine;
  const bool m = u.measured;
  std::vector<double> v = {static_cast<double>(r.status),
                           r.new_keyframe ? 1.0 : 0.0,
                           static_cast<double>(r.new_keyframe ? r.keyframe_id + 1 : r.keyframe_id),
                           static_cast<double>(r.detected),
                           static_cast<double>(r.stereo_matched),
                           static_cast<double>(r.tracked),
                           static_cast<double>(r.selected),
                           static_cast<double>(r.inliers),
                           r.reprojection_rms_px,
                           r.mean_intensity,
                           r.exposure_gain,
                           m ? r.information_eigenvalues(0) : kNaN,
                           m ? r.information_eigenvalues(5) : kNaN,
                           m ? u.chi2 : kNaN,
                           m ? u.inflation : kNaN,
                           u.applied ? 1.0 : 0.0,
                           u.applied ? u.correction.head<3>().norm() : kNaN,
                           u.applied ? u.correction.tail<3>().norm() : kNaN,
                           m ? u.T_KB.translation().x() : kNaN,
                           m ? u.T_KB.translation().y() : kNaN,
                           m ? u.T_KB.translation().z() : kNaN};
  for (int i = 0; i < 6; ++i) v.push_back(m ? u.information(i, i) : kNaN);
  for (int i = 0; i < 6; ++i) v.push_back(m ? u.prior_information(i) : kNaN);
  return v;
}

}  // namespace gauntlet::estimator
