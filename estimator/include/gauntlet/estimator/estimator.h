// The estimator feed interface. An estimator consumes core measurement
// messages in timestamp order, exactly as it would on a robot, and publishes
// its state estimate at the IMU rate. It never sees ground truth.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "gauntlet/core/diagnostics.h"
#include "gauntlet/core/frames.h"
#include "gauntlet/core/messages.h"

namespace gauntlet::estimator {

// A parameter value from a scenario's `estimators[i].params`.
using ParamValue = std::variant<bool, double, std::string>;
using ParamMap = std::map<std::string, ParamValue>;

// A LiDAR as its calibration describes it.
struct LidarCalibration {
  std::string name;                 // sensor name, as in LidarScan::sensor
  Pose X_BS = Pose::Identity();     // sensor in body (extrinsic calibration)
  double rate_hz = 10.0;            // sweeps per second
  double min_range_m = 0.0;         // the driver's range limits, m
  double max_range_m = 0.0;
  double range_noise_m = 0.0;       // 1σ range noise from the datasheet, m
};

// A camera or stereo pair as its calibration describes it. The camera frame
// C is OpenCV's (x right, y down, z along the optical axis); a stereo pair is
// rectified: the right camera sits baseline_m along +x_C of the left with the
// same intrinsics and orientation.
struct CameraCalibration {
  std::string name;                // left / mono stream, as in CameraFrame::sensor
  std::string right_name;          // right stream of a stereo pair; empty for a mono camera
  Pose X_BC = Pose::Identity();    // left camera in body (extrinsic calibration)
  int width = 0;                   // px
  int height = 0;                  // px
  double fx = 0.0, fy = 0.0;       // focal lengths, px
  double cx = 0.0, cy = 0.0;       // principal point, px from the top-left corner
  // Radial-tangential (Brown-Conrady, OpenCV's order) distortion of the
  // delivered images.
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  double baseline_m = 0.0;         // m; 0 for a mono camera
  double rate_hz = 0.0;            // frames per second
  bool stereo() const { return !right_name.empty(); }
};

// What a robot knows before it moves: its calibration and its start state.
struct EstimatorContext {
  std::string platform;          // the robot's type (ugv, quadrotor, ...): a learned model's head
  Pose X_BI = Pose::Identity();  // IMU in body (extrinsic calibration)
  // Continuous-time IMU noise densities from the sensor's datasheet.
  double gyro_noise_density = 0.0;   // rad/s/√Hz
  double gyro_random_walk = 0.0;     // rad/s²/√Hz
  double accel_noise_density = 0.0;  // m/s²/√Hz
  double accel_random_walk = 0.0;    // m/s³/√Hz
  double gyro_bias_tau_s = 0.0;      // s; > 0: Gauss-Markov bias with this time constant
  double accel_bias_tau_s = 0.0;     // s; > 0: Gauss-Markov bias with this time constant
  double imu_rate_hz = 200.0;
  // 1σ per axis of the IMU biases at the start (turn-on bias and the
  // stationary spread of a Gauss-Markov bias).
  double initial_gyro_bias_sigma = 0.0;   // rad/s
  double initial_accel_bias_sigma = 0.0;  // m/s²
  // 1σ per axis of the error of the start state below (0 = exact).
  double initial_attitude_sigma_rad = 0.0;
  double initial_position_sigma_m = 0.0;
  double initial_velocity_sigma_mps = 0.0;
  // Known initial state (a robot starts from a surveyed pose, at rest or not).
  Timestamp t0 = 0;
  Pose X_WB0 = Pose::Identity();
  Eigen::Vector3d v_WB0_W = Eigen::Vector3d::Zero();
  // The robot's LiDARs, in the scenario's order.
  std::vector<LidarCalibration> lidars;
  // The robot's cameras, in the scenario's order.
  std::vector<CameraCalibration> cameras;
};


class Estimator {
 public:
  Estimator(const Estimator&) = delete;
  Estimator& operator=(const Estimator&) = delete;
  virtual ~Estimator() = default;

  // The instance name from the scenario (e.g. "dr").
  virtual std::string_view name() const = 0;
  // Consumes one IMU sample; samples arrive in strictly increasing time.
  virtual void AddImu(const ImuSample& sample) = 0;
  // Consumes one LiDAR scan; ignored by estimators that do not use LiDAR.
  virtual void AddLidar(const LidarScan& /*scan*/) {}
  // Consumes one camera image; ignored by estimators that do not use cameras.
  virtual void AddImage(const CameraFrame& /*frame*/) {}
  // The latest estimate (at the time of the latest IMU sample).
  virtual StateEstimate Estimate() const = 0;
  // Diagnostics of every update so far (deterministic: no wall-clock
  // time), or nullptr for an estimator without exteroceptive updates.
  virtual const DiagnosticsTable* UpdateDiagnostics() const { return nullptr; }
  // Wall-clock time of each update's stages, s, one row per update (not
  // deterministic, kept apart from UpdateDiagnostics), or nullptr.
  virtual const DiagnosticsTable* UpdateTiming() const { return nullptr; }
  // Every engine switch so far (adaptive engine selection), or nullptr for
  // an estimator without engine selection.
  virtual const std::vector<EngineEvent>* EngineEvents() const { return nullptr; }

 protected:
  Estimator() = default;
};

// One accepted parameter of an estimator type.
struct ParamSpec {
  std::string name;
  ParamValue default_value;
  double min = 0.0;  // bounds for numeric parameters
  double max = 0.0;
  std::string description;
  // A string parameter's allowed values (empty: any string). The scenario
  // loader rejects any other value, naming the valid ones.
  std::vector<std::string> choices = {};
  // A numeric parameter that counts something: the scenario loader rejects
  // a value that is not a whole number (2.5 iterations) rather than round it.
  bool integer = false;
  // A numeric parameter that must be at least another numeric parameter of
  // the same type (named here), whether either is set or left at its
  // default; the scenario loader checks it and names both values.
  std::string at_least = {};
};

// One registered estimator type.
struct EstimatorType {
  std::string type;
  std::string description;
  std::vector<ParamSpec> params;
  // It registers LiDAR scans: a scenario must have a LiDAR, and a string
  // parameter `lidar`, when set, must name one.
  bool needs_lidar = false;
  // It tracks stereo images: a scenario must have a stereo camera, and a
  // string parameter `camera`, when set, must name one.
  bool needs_stereo_camera = false;
};

// Every estimator type the factory can create.
const std::vector<EstimatorType>& EstimatorTypes();

// The registered type names, comma separated (for error messages).
std::string EstimatorTypeList();

// Looks a type up; nullptr when unknown.
const EstimatorType* FindEstimatorType(std::string_view type);

// Creates an estimator. `params` must already be validated against the
// type's ParamSpecs (missing ones take their defaults). Throws InputError for
// an unknown type, listing the valid ones.
std::unique_ptr<Estimator> CreateEstimator(const std::string& type, const std::string& name,
                                           const ParamMap& params,
                                           const EstimatorContext& context);

}  // namespace gauntlet::estimator
