// A scenario (schema `gauntlet: 1`): world, platform, route, sensors,
// estimators, degradation timeline and assertions. Loaded from YAML by
// LoadScenario(), which validates every field strictly; the struct holds the
// fully resolved configuration (presets expanded, defaults filled).
#pragma once

#include <cstdint>
#include <map>
#include <set>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/error.h"
#include "gauntlet/estimator/estimator.h"
#include "gauntlet/eval/assertion.h"
#include "gauntlet/sensors/imu_model.h"
#include "gauntlet/sensors/camera_config.h"
#include "gauntlet/sensors/lidar_config.h"

namespace gauntlet::harness {

// Where the world is placed: the world frame of the assets is moved by
// yaw about z, then offset, so degeneracy checks can move a world anywhere.
struct WorldPlacement {
  std::string name;                                    // a world in assets/worlds
  Eigen::Vector3d offset_m = Eigen::Vector3d::Zero();  // m
  double yaw_deg = 0.0;                                // deg
};

// A route point: the platform's reference ground point (z = floor height
// under it; platforms add their own nominal height), the speed towards the
// next point and an optional stop there.
struct Waypoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // m, world frame (after placement)
  double speed_mps = 1.0;                         // m/s towards the next point, > 0
  double dwell_s = 0.0;                           // s stopped at this point
};

struct RouteSpec {
  enum class Kind { kNamed, kWaypoints, kLoop, kFigure8, kLine, kStairs, kStopAndGo };
  Kind kind = Kind::kNamed;
  std::string name;                      // kNamed: a route of the world
  // kWaypoints: the given points; every other kind: filled by the loader
  // (named routes placed, generators generated), so a driver follows
  // `waypoints` (and `closed`) whatever the kind.
  std::vector<Waypoint> waypoints;
  // Generator parameters (kLoop, kFigure8, kLine, kStairs, kStopAndGo).
  Eigen::Vector3d start_m = Eigen::Vector3d::Zero();  // m: centre (loop, figure8) or start
  double heading_deg = 0.0;   // deg, direction of travel at the start
  double radius_m = 2.0;      // loop radius; figure8 lobe radius
  double length_m = 10.0;     // line, stop_and_go length
  double speed_mps = 1.0;     // m/s
  int laps = 1;               // loop, figure8: repetitions
  double stop_every_m = 5.0;  // stop_and_go: distance between stops
  double stop_s = 2.0;        // stop_and_go: time of each stop
  int steps = 10;             // stairs: number of steps
  double step_rise_m = 0.17;  // stairs: rise per step
  double step_run_m = 0.28;   // stairs: run per step
  // The path returns from the last waypoint to the first: kWaypoints as
  // written, kNamed from the catalog; generated loops repeat their first
  // point instead and leave it false.
  bool closed = false;
};

struct SensorsSpec {
  sensors::ImuConfig imu;
  std::vector<sensors::LidarConfig> lidars;  // `sensors.lidar`: none, one (a map) or a list
  std::vector<sensors::CameraConfig> cameras;  // `sensors.camera`: none, one (a map) or a list
};

// The stream (recording folder) of a camera's depth: depth<N> for cam<N>,
// else <name>_depth. Sensor names must not collide with it.
std::string DepthStreamName(const std::string& camera);

struct EstimatorSpec {
  std::string name;  // unique instance name
  std::string type;  // a factory type
  estimator::ParamMap params;  // defaults filled
  SourceLocation where;
};

// A degradation event on the timeline; its type and parameters are validated
// against Catalog::degradation_types (filled from the modules that implement
// them).
struct DegradationEvent {
  std::string type;
  std::string name;  // unique; defaults to "<type>_<index>"
  double from_s = 0.0;
  double to_s = 0.0;
  std::map<std::string, double> params;           // type-specific numbers, validated
  std::map<std::string, Eigen::Vector3d> vectors;  // type-specific 3-vectors
  std::map<std::string, std::string> choices;      // type-specific named choices
  // Parameters of another shape or region than the event's (at their
  // defaults, unused): left out of the resolved configuration.
  std::set<std::string> inapplicable;
  SourceLocation where;
};

struct Scenario {
  std::string file;  // the file it came from ("" when built in code)
  std::string name;
  std::string description;
  std::uint64_t seed = 1;
  int seeds = 1;              // number of seeds: seed, seed+1, ...
  double duration_s = 10.0;   // s of simulated time, > 0
  double physics_rate_hz = 1000.0;
  WorldPlacement world;
  std::string platform;
  RouteSpec route;
  SensorsSpec sensors;
  std::vector<EstimatorSpec> estimators;
  std::vector<DegradationEvent> degradations;
  std::vector<eval::Assertion> expect;
};

}  // namespace gauntlet::harness
