// The `vio` estimator: the stereo visual odometry engine against the IMU
// alone (visual_tracker.h over inertial_filter.h). Per IMU sample the
// inertial state is propagated; every stereo pair's measurement is fused
// with the inertial prediction and the full state conditioned on it.
// Keyframes take the estimator's body pose at their frame: drift grows per
// keyframe, not per frame.
#pragma once

#include <string>
#include <vector>

#include "gauntlet/estimator/estimator.h"
#include "gauntlet/estimator/inertial_filter.h"
#include "gauntlet/estimator/visual_tracker.h"

namespace gauntlet::estimator {

struct VioParams {
  VisualTrackerParams tracker;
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
  std::string name_;
  VioParams params_;
  InertialFilter inertial_;
  VisualTracker tracker_;
  Timestamp last_update_ = 0;
  DiagnosticsTable diagnostics_;
  DiagnosticsTable timing_;
};

}  // namespace gauntlet::estimator
