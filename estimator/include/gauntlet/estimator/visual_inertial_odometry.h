// The `vio` estimator: the stereo visual odometry engine
// (visual/stereo_visual_odometry.h) with the inertial core
// (inertial_filter.h), vision alone against the IMU.
//
// Per IMU sample the inertial state is propagated. Per stereo pair (left and
// right frames of one stamp t, delivered after their exposure):
//   1. the IMU's motion since the previous frame predicts the camera's
//      (T_PC), which starts the engine's tracks and its pose search;
//   2. the engine returns the camera in its keyframe, T_KC, with a 6×6
//      covariance; with the body pose the estimator held when that keyframe
//      was taken, it is a measurement of the body pose at t,
//      X_WB = X_WB,K X_BC T_KC X_CB, carried to the filter's time by the
//      IMU's motion over the frame's latency;
//   3. the measurement is fused with the inertial prediction,
//      information-weighted per axis (its covariance inflated beyond a χ²
//      gate, rejected far beyond it), and the full state is conditioned on
//      the result (velocity and biases follow).
// Keyframes take the estimator's body pose at their frame: drift grows per
// keyframe, not per frame.
#pragma once

#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gauntlet/estimator/deskew.h"
#include "gauntlet/estimator/estimator.h"
#include "gauntlet/estimator/inertial_filter.h"
#include "gauntlet/estimator/visual/stereo_visual_odometry.h"

namespace gauntlet::estimator {

struct VioParams {
  std::string camera;  // the stereo camera to use; "" takes the first stereo one
  visual::VisualOdometryParams visual;
  // A measurement whose innovation δᵀ (Σ_prior + Σ_vision)⁻¹ δ exceeds this
  // has its covariance inflated until it sits on it (χ² with 6 degrees of
  // freedom: 22.5 is its 99.9 % point); beyond reject_innovation_chi2 it is
  // rejected and the engine starts a new keyframe.
  double max_innovation_chi2 = 22.5;
  double reject_innovation_chi2 = 2000.0;
  double static_init_s = 0.5;  // as LioParams::static_init_s
  // The estimate reads degraded when vision has not updated it for this long, s.
  double degraded_after_s = 1.0;
};

std::vector<ParamSpec> VioParamSpecs();
// Throws InputError naming the parameter when a value is invalid.
VioParams VioParamsFrom(const ParamMap& params);

class VisualInertialOdometry final : public Estimator {
 public:
  // Throws InputError if the context has no stereo camera, or not the named one.
  VisualInertialOdometry(std::string name, const VioParams& params, const EstimatorContext& context);

  std::string_view name() const override { return name_; }
  void AddImu(const ImuSample& sample) override;
  void AddImage(const CameraFrame& frame) override;
  StateEstimate Estimate() const override;
  const DiagnosticsTable* UpdateDiagnostics() const override { return &diagnostics_; }
  const DiagnosticsTable* UpdateTiming() const override { return &timing_; }

 private:
  // The propagated body pose at t (interpolated along the poses since the
  // filter's last restart; the oldest or newest outside them).
  Pose PredictedPoseAt(Timestamp t) const;
  void ProcessPair(Timestamp t, const CameraFrame& left, const CameraFrame& right);

  std::string name_;
  VioParams params_;
  CameraCalibration camera_;
  InertialFilter inertial_;
  std::unique_ptr<visual::StereoVisualOdometry> engine_;

  std::deque<StampedPose> poses_;  // body poses (X_WS with S = B) since the last restart
  int pose_resets_ = -1;
  std::optional<CameraFrame> pending_left_;
  std::int64_t keyframe_id_ = -1;
  Pose X_WB_keyframe_ = Pose::Identity();
  std::optional<Pose> X_WB_previous_frame_;  // the estimate at the previous pair's stamp
  Timestamp last_update_ = 0;
  DiagnosticsTable diagnostics_;
  DiagnosticsTable timing_;
};

}  // namespace gauntlet::estimator
