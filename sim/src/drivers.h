// Platform drivers: the controllers that make each platform follow its route
// with real MuJoCo dynamics. Private to sim/.
#pragma once

#include <memory>
#include <string>

#include <Eigen/Core>
#include <mujoco/mujoco.h>

#include "gauntlet/sim/route.h"

namespace gauntlet::sim {

// Smooth reference along the route: a PathFollower's point passed through a
// critically damped second-order filter, so that position, velocity and
// acceleration references stay continuous at polyline corners.
class SmoothReference {
 public:
  SmoothReference(const Path& path, const PathFollower::Options& options, double height_m,
                  double bandwidth_rad_s);
  void Advance(double dt_s);
  const Eigen::Vector3d& p() const { return p_; }  // m, world
  const Eigen::Vector3d& v() const { return v_; }  // m/s
  const Eigen::Vector3d& a() const { return a_; }  // m/s²
  double yaw() const { return yaw_; }              // rad, heading of travel
  double yaw_rate() const { return yaw_rate_; }    // rad/s
  const PathFollower& follower() const { return follower_; }
  const Path& path() const { return path_; }

 private:
  const Path& path_;
  PathFollower follower_;
  double height_m_;
  double w_;
  Eigen::Vector3d p_, v_, a_;
  double yaw_ = 0.0, yaw_rate_ = 0.0;
};

class Driver {
 public:
  virtual ~Driver() = default;
  // Sets d->ctrl and/or d->xfrc_applied for the step starting at t_s. With
  // dt_s = 0 the reference does not move: the platform holds its start.
  virtual void Control(const mjModel* m, mjData* d, double t_s, double dt_s) = 0;
  // Distance from the platform to where it should be, m (for the tracking check).
  virtual double TrackingError(const mjModel* m, const mjData* d) const = 0;
  // Largest tracking error tolerated before the run fails, m.
  virtual double MaxTrackingError() const = 0;
  // Initialises joint positions for the start (legs), after qpos of the base is set.
  virtual void InitJoints(const mjModel* /*m*/, mjData* /*d*/) {}
  // The specific force the IMU's mount feels and the rigid-body physics does
  // not produce (a wheeled robot's rolling vibration), IMU frame, m/s², at
  // the state of `d` after mj_step2's sensors. `imu_site` is the IMU's site.
  virtual Eigen::Vector3d MountVibration(const mjData* /*d*/, int /*imu_site*/) const {
    return Eigen::Vector3d::Zero();
  }
};

// Creates the driver of a platform. `base` is the platform's body id.
std::unique_ptr<Driver> CreateDriver(const std::string& platform, const mjModel* m, int base,
                                     const Path& path);

// Height of the body origin above the floor for a platform at rest, m.
double PlatformNominalHeight(const std::string& platform);

}  // namespace gauntlet::sim
