// The physics side of a run: a world and a platform composed into one
// MuJoCo model, stepped at the physics rate by the platform's driver
// (controller) following a route. Each step yields the ground-truth body
// state and the true IMU signals at the step's start time.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/frames.h"
#include "gauntlet/core/messages.h"
#include "gauntlet/core/time.h"
#include "gauntlet/sim/route.h"

namespace gauntlet::sim {

struct SimulationConfig {
  std::string world;                   // a bundled world (WorldNames())
  Pose X_WA = Pose::Identity();        // placement of the world's asset frame A in W
  std::string platform;                // a platform (PlatformNames())
  std::vector<RoutePoint> route;       // in W (after placement), >= 1 point
  bool route_closed = false;
  double physics_rate_hz = 1000.0;     // Hz; 1e9 / rate must be an integer number of ns
  // Overrides the IMU site's position in the body frame, m.
  std::optional<Eigen::Vector3d> imu_position_B;
};

// The state of one physics step, at its start time t.
struct SimSample {
  GroundTruthState truth;
  Eigen::Vector3d w_WI_I = Eigen::Vector3d::Zero();  // true angular rate of the IMU, rad/s
  Eigen::Vector3d f_I = Eigen::Vector3d::Zero();     // true specific force a - g at the IMU, m/s²
  // What the IMU's mount adds to f_I and the rigid-body motion does not
  // hold (a wheeled platform's rolling vibration, sim/src/drivers.cpp),
  // m/s², IMU frame; the IMU measures f_I + f_mount_I.
  Eigen::Vector3d f_mount_I = Eigen::Vector3d::Zero();
};

class Simulation {
 public:
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  // Composes and loads the model; places the platform at rest at the route's
  // start, facing along its first segment. Throws InputError for unknown
  // names or a bad route, RunError when MuJoCo rejects the model.
  explicit Simulation(const SimulationConfig& config);
  ~Simulation();

  // Advances one physics step. Returns the state at the step's start.
  // Throws RunError when the platform flips, leaves the world's bounds or
  // cannot track the route, or MuJoCo reports an instability.
  SimSample Step();

  // Simulated time of the next step's start, ns.
  Timestamp time() const;
  // Physics step, ns.
  Timestamp step_ns() const;
  // IMU site in the body frame.
  Pose X_BI() const;
  // A named mount site (e.g. "lidar0", "cam0") in the body frame.
  Pose MountInBody(const std::string& site) const;
  // Id of a body by name (-1 when there is none), for BodyPose.
  int FindBody(const std::string& name) const;
  // Pose in W of body `id` at the start time of the last Step() (at t = 0
  // before the first). Throws RunError for an invalid id.
  Pose BodyPose(int id) const;
  // The composed MJCF text of the full world with the platform (what sensors see).
  const std::string& mjcf() const;
  // Geoms of the physics model: the full world's minus the static geoms out
  // of the platform's reach along its route.
  int physics_geom_count() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gauntlet::sim
