// The visual engine wired to the inertial core: what the `vio` estimator
// and the fusion of `super_odometry` share. Per stereo pair (the left and
// right frames of one stamp t, delivered after their exposure):
//   1. the IMU's motion since the previous pair predicts the camera's
//      (T_PC), which starts the engine's tracks and its pose search;
//   2. the engine's T_KC, with the body pose the estimator held when that
//      keyframe was taken, is a measurement of the body pose at t,
//      X_WB = X_WB,K X_BC T_KC X_CB, carried to the filter's time by the
//      IMU's motion over the frame's latency; its information goes to the
//      body frame through the adjoint of X_BC;
//   3. against the inertial prediction its innovation's χ² (6 dof) decides
//      its weight: beyond `max_innovation_chi2` the covariance is inflated
//      until the innovation sits on the gate (a velocity error the prior is
//      too sure of is still corrected, a far outlier moves the state by
//      little); beyond `reject_innovation_chi2` it is rejected and the
//      engine starts a new keyframe.
// The owner decides whether a measurement is applied (Apply(): fused with
// the prediction, information-weighted per axis, and the full 15-state
// conditioned on the result). Keyframes take the estimator's body pose at
// their frame (Finish()).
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

struct VisualTrackerParams {
  std::string camera;  // the stereo camera to use; "" takes the first stereo one
  visual::VisualOdometryParams visual;
  double max_innovation_chi2 = 22.5;      // the χ²(6) 99.9 % point
  double reject_innovation_chi2 = 2000.0;
};

// The visual parameters a scenario can set (shared by `vio` and
// `super_odometry`), and reading them from a validated map. The switch of
// the adaptive feature selection is the estimator's own (in
// `super_odometry` one switch serves LiDAR and vision).
std::vector<ParamSpec> VisualTrackerParamSpecs();
VisualTrackerParams VisualTrackerParamsFrom(const ParamMap& params);

// One stereo pair's measurement.
struct VisualUpdate {
  Timestamp t = 0;                        // the pair's stamp, ns
  visual::VisualOdometryResult engine;
  bool measured = false;                  // a body-pose measurement exists
  Pose X_WB = Pose::Identity();           // measured body pose at the filter's time
  Matrix6d information = Matrix6d::Zero();  // body tangent, inflation applied
  Pose T_KB = Pose::Identity();           // the body at t in the body at the keyframe
  Vector6d prior_information = Vector6d::Zero();  // diagonal of the inertial prior's, per axis
  double chi2 = 0.0;
  double inflation = 1.0;
  bool rejected = false;
  bool applied = false;
  Vector6d correction = Vector6d::Zero();  // fused ⊟ prior when applied
  Pose X_tT = Pose::Identity();           // the IMU's motion from t to the filter's time
  Pose X_WB_t = Pose::Identity();         // the predicted body pose at t
  double engine_s = 0.0;                  // wall time of the engine, s
};

class VisualTracker {
 public:
  // Throws InputError if the context has no stereo camera, or not the named
  // one, or a parameter is invalid.
  VisualTracker(const std::string& estimator, const VisualTrackerParams& params, const EstimatorContext& context);
  ~VisualTracker();

  const CameraCalibration& camera() const { return camera_; }

  // Follows the filter's propagation: call after every accepted AddImu.
  void FollowImu(const InertialFilter& filter);
  // Call after every ConditionOnPose the owner makes (other than Apply()):
  // the poses kept since the filter's last restart move with its correction
  // (world frame, left: X_post X_pred⁻¹).
  void Shift(const InertialFilter& filter, const Pose& correction);

  // Takes one frame; when it completes a stereo pair, runs the engine and
  // forms the measurement (not yet applied). Throws InputError for frames
  // that are not 8-bit grey of the calibrated size.
  std::optional<VisualUpdate> AddImage(const CameraFrame& frame, const InertialFilter& filter);
  // Fuses a measured, not rejected update with the filter's prediction and
  // conditions the filter on the result.
  void Apply(VisualUpdate& update, InertialFilter& filter);
  // Ends the pair: the keyframe bookkeeping with the estimate at its frame
  // (call after Apply(), or instead of it).
  void Finish(const VisualUpdate& update, const InertialFilter& filter);

  // Diagnostics columns of an update and their values.
  static std::vector<std::string> ColumnNames();
  static std::vector<double> Values(const VisualUpdate& update);

 private:
  void Restart(const InertialFilter& filter);
  Pose PredictedPoseAt(Timestamp t) const;

  std::string estimator_;
  VisualTrackerParams params_;
  CameraCalibration camera_;
  std::unique_ptr<visual::StereoVisualOdometry> engine_;
  std::deque<StampedPose> poses_;  // body poses (X_WS with S = B) since the filter's last restart
  int pose_resets_ = -1;
  std::optional<CameraFrame> pending_left_;
  std::int64_t keyframe_id_ = -1;
  Pose X_WB_keyframe_ = Pose::Identity();
  std::optional<Pose> X_WB_previous_frame_;  // the estimate at the previous pair's stamp
};

}  // namespace gauntlet::estimator
