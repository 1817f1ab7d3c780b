#include <algorithm>

#include "gauntlet/core/error.h"
#include "gauntlet/estimator/estimator.h"
#include "gauntlet/estimator/imu_dead_reckoning.h"
#include "gauntlet/estimator/learned_inertial_odometry.h"
#include "gauntlet/estimator/lidar_inertial_odometry.h"
#include "gauntlet/estimator/visual_inertial_odometry.h"

namespace gauntlet::estimator {

const std::vector<EstimatorType>& EstimatorTypes() {
  static const std::vector<EstimatorType> types = {
      {"imu_dead_reckoning",
       "strapdown IMU integration from the known initial state, no correction", {}},
      {"super_odometry",
       "LiDAR-visual-inertial odometry with adaptive feature selection, adaptive state direction, "
       "obscurant filtering, adaptive scale and adaptive engine selection (Super Odometry levels 1-3; vision "
       "with a stereo camera)",
       LioParamSpecs(LioVariant::kSuperOdometry), true},
      {"lio_no_adaptation",
       "the same LiDAR-inertial odometry with every adaptation off: unit residual weights, "
       "no direction priors, no obscurant filter, fixed scale, no vision",
       LioParamSpecs(LioVariant::kNoAdaptation), true},
      {"fixed_weight_fusion",
       "the engines of super_odometry (LiDAR, stereo vision, IMU) fused with fixed weights: no direction split, "
       "no engine selection",
       LioParamSpecs(LioVariant::kFixedWeightFusion), true, true},
      {"learned_imu",
       "the learned inertial odometry alone: gyro attitude, network velocity per 1 s window (Super Odometry "
       "level 4, no exteroception)",
       LearnedImuParamSpecs()},
      {"vio",
       "stereo visual-inertial odometry: KLT tracks weighted by their tracking-Hessian covariance, PnP and a "
       "covariance-weighted refinement against keyframes, fused with the IMU prediction",
       VioParamSpecs(), false, true},
  };
  return types;
}

std::string EstimatorTypeList() {
  std::string valid;
  for (const auto& t : EstimatorTypes()) valid += (valid.empty() ? "" : ", ") + t.type;
  return valid;
}

const EstimatorType* FindEstimatorType(std::string_view type) {
  const auto& types = EstimatorTypes();
  const auto it = std::find_if(types.begin(), types.end(),
                               [&](const EstimatorType& t) { return t.type == type; });
  return it == types.end() ? nullptr : &*it;
}

std::unique_ptr<Estimator> CreateEstimator(const std::string& type, const std::string& name,
                                           const ParamMap& params,
                                           const EstimatorContext& context) {
  if (type == "imu_dead_reckoning") return std::make_unique<ImuDeadReckoning>(name, context);
  if (type == "super_odometry" || type == "lio_no_adaptation" || type == "fixed_weight_fusion") {
    const LioVariant variant = type == "super_odometry"      ? LioVariant::kSuperOdometry
                               : type == "lio_no_adaptation" ? LioVariant::kNoAdaptation
                                                             : LioVariant::kFixedWeightFusion;
    // Parameters not given take their defaults (the scenario loader fills
    // them in; a caller building its own map may leave them out).
    ParamMap filled;
    for (const ParamSpec& spec : LioParamSpecs(variant)) filled[spec.name] = spec.default_value;
    for (const auto& [key, value] : params) filled[key] = value;
    return std::make_unique<LidarInertialOdometry>(name, LioParamsFrom(filled, variant), context);
  }
  if (type == "vio") {
    ParamMap filled;
    for (const ParamSpec& spec : VioParamSpecs()) filled[spec.name] = spec.default_value;
    for (const auto& [key, value] : params) filled[key] = value;
    return std::make_unique<VisualInertialOdometry>(name, VioParamsFrom(filled), context);
  }
  if (type == "learned_imu") {
    return std::make_unique<LearnedInertialOdometry>(name, LearnedImuParamsFrom(params), context);
  }
  throw InputError("estimator type = " + type + ": unknown estimator type; valid: " +
                   EstimatorTypeList());
}

}  // namespace gauntlet::estimator
