#include "gauntlet/estimator/visual_inertial_odometry.h"

#include <chrono>
#include <utility>

#include "gauntlet/core/error.h"

namespace gauntlet::estimator {

std::vector<ParamSpec> VioParamSpecs() {
  const VioParams d;
  std::vector<ParamSpec> specs = VisualTrackerParamSpecs();
  specs.push_back({"adaptive_feature_selection", d.tracker.visual.adaptive_feature_selection, 0, 0,
                   "weight tracks by their tracking-Hessian covariance and keep the informative, well-conditioned "
                   "ones"});
  specs.push_back({"static_init_s", d.static_init_s, 0, 10,
                   "seconds at rest at the start used to initialise the IMU biases"});
  specs.push_back({"degraded_after_s", d.degraded_after_s, 0.01, 1e6,
                   "the estimate reads degraded when vision has not updated it for this long, s"});
  return specs;
}

VioParams VioParamsFrom(const ParamMap& m) {
  VioParams p;
  p.tracker = VisualTrackerParamsFrom(m);
  p.tracker.visual.adaptive_feature_selection = std::get<bool>(m.at("adaptive_feature_selection"));
  p.static_init_s = std::get<double>(m.at("static_init_s"));
  p.degraded_after_s = std::get<double>(m.at("degraded_after_s"));
  return p;
}

VisualInertialOdometry::VisualInertialOdometry(std::string name, const VioParams& params,
                                               const EstimatorContext& context)
    : name_(std::move(name)),
      params_(params),
      inertial_(context, params.static_init_s),
      tracker_(name_, params.tracker, context) {
  diagnostics_.columns = VisualTracker::ColumnNames();
  for (const char* b : {"bias_gyro_x", "bias_gyro_y", "bias_gyro_z", "bias_accel_x", "bias_accel_y", "bias_accel_z"}) {
    diagnostics_.columns.push_back(b);
  }
  timing_.columns = {"photometric_s", "tracking_s", "pose_s", "keyframe_s", "total_s"};
}

void VisualInertialOdometry::AddImu(const ImuSample& sample) {
  if (inertial_.AddImu(sample)) tracker_.FollowImu(inertial_);
}

void VisualInertialOdometry::AddImage(const CameraFrame& frame) {
  const auto t0 = std::chrono::steady_clock::now();
  std::optional<VisualUpdate> u = tracker_.AddImage(frame, inertial_);
  if (!u) return;
  tracker_.Apply(*u, inertial_);
  tracker_.Finish(*u, inertial_);
  if (u->applied) last_update_ = inertial_.time();
  std::vector<double> row = VisualTracker::Values(*u);
  for (int i = 0; i < 3; ++i) row.push_back(inertial_.bias_gyro()(i));
  for (int i = 0; i < 3; ++i) row.push_back(inertial_.bias_accel()(i));
  diagnostics_.Add(u->t, std::move(row));
  const visual::VisualOdometryResult& r = u->engine;
  timing_.Add(u->t, {r.photometric_s, r.tracking_s, r.pose_s, r.keyframe_s,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()});
}

StateEstimate VisualInertialOdometry::Estimate() const {
  const Timestamp since = last_update_ > 0 ? last_update_ : inertial_.context().t0;
  const bool fresh = ToSeconds(inertial_.time() - since) <= params_.degraded_after_s;
  return inertial_.Estimate(fresh ? EstimatorStatus::kOk : EstimatorStatus::kDegraded);
}

}  // namespace gauntlet::estimator
