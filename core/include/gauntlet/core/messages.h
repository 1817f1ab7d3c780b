// Measurement and estimate messages: the only data that crosses from the
// harness's sensors into an estimator. Plain copyable value types; units in
// comments; frames in monogram notation (core/frames.h).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/axes.h"
#include "gauntlet/core/frames.h"
#include "gauntlet/core/time.h"

namespace gauntlet {

// One IMU sample in the IMU frame I.
struct ImuSample {
  Timestamp t = 0;                                // ns, sample time
  Eigen::Vector3d w_I = Eigen::Vector3d::Zero();  // angular rate, rad/s
  Eigen::Vector3d a_I = Eigen::Vector3d::Zero();  // specific force a - g, m/s²
};

// One LiDAR return as a driver delivers it, in the sensor frame S.
struct LidarPoint {
  float x = 0, y = 0, z = 0;        // m, sensor frame
  float intensity = 0;              // 0-255
  float t = 0;                      // s from the scan start
  std::uint16_t ring = 0;           // beam index
  std::uint8_t return_index = 0;    // 0 = strongest or first return
};

// One LiDAR sweep.
struct LidarScan {
  Timestamp t_start = 0;            // ns, time of the first ray
  std::string sensor;               // sensor name, e.g. "lidar0"
  std::vector<LidarPoint> points;
};

// One camera image. Pixels are owned by the message (shared, immutable).
struct CameraFrame {
  Timestamp t = 0;                  // ns, mid-exposure
  std::string sensor;               // sensor name, e.g. "cam0"
  int camera_index = 0;             // 0 left / mono, 1 right of a stereo rig
  int width = 0;                    // px
  int height = 0;                   // px
  int channels = 1;                 // 1 grey, 3 RGB
  std::shared_ptr<const std::vector<std::uint8_t>> pixels;  // row-major, 8 bit
};

// Health of an estimator's output. Run-time conditions are data, not errors.
enum class EstimatorStatus { kNotInitialized, kOk, kDegraded, kDiverged };

const char* ToString(EstimatorStatus status);

// An estimator's belief about the body state at time t.
struct StateEstimate {
  Timestamp t = 0;                                   // ns
  Pose X_WB = Pose::Identity();                      // body in world
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();  // m/s, world frame
  // Covariance of the pose error δ = [ρ; φ] in the 6-axis order
  // [x y z roll pitch yaw], body axes: p_true = p_WB + R_WB ρ and
  // R_true = R_WB Exp(φ) (translation and rotation perturbed apart), m² and
  // rad².
  std::optional<Matrix6d> covariance;
  // The IMU biases the estimator subtracts, IMU frame (zero for an
  // estimator that assumes none).
  Eigen::Vector3d b_g_I = Eigen::Vector3d::Zero();  // rad/s
  Eigen::Vector3d b_a_I = Eigen::Vector3d::Zero();  // m/s²
  EstimatorStatus status = EstimatorStatus::kNotInitialized;
};

// An estimator switching one of its engines on or off (adaptive engine
// selection), with why.
struct EngineEvent {
  Timestamp t = 0;        // ns
  std::string engine;     // e.g. "lidar", "vision"
  bool on = false;        // switched on (true) or off
  std::string reason;
};

// The true body state at time t. Only eval/ and reports/ receive it; it never
// reaches an estimator.
struct GroundTruthState {
  Timestamp t = 0;                                   // ns
  Pose X_WB = Pose::Identity();                      // body in world
  Eigen::Vector3d v_WB_W = Eigen::Vector3d::Zero();  // m/s, world frame
  Eigen::Vector3d w_WB_B = Eigen::Vector3d::Zero();  // rad/s, body frame
};

using Trajectory = std::vector<StateEstimate>;
using GroundTruthTrajectory = std::vector<GroundTruthState>;

}  // namespace gauntlet
