// Everything the scenario loader validates names against: the worlds with
// their zones and named routes, the platforms, the IMU presets, the estimator
// types, the degradation types and the metric names an `expect` assertion may
// bound. The loader never looks anything up on its own; the caller fills a
// Catalog (the harness from assets/ and the factories, tests by hand), so the
// loader can be tested without assets and the same file validates the same
// way wherever the catalog is the same.
#pragma once

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "gauntlet/estimator/estimator.h"
#include "gauntlet/harness/scenario.h"
#include <Eigen/Core>

#include "gauntlet/sensors/imu_model.h"
#include "gauntlet/sensors/camera_config.h"
#include "gauntlet/sensors/lidar_config.h"

namespace gauntlet::harness {

// A route stored with a world (`route: NAME` in a scenario).
struct RouteInfo {
  // Platforms that may drive it; empty = every platform.
  std::vector<std::string> platforms;
  // The route in the world's asset frame (before placement); the loader
  // places them (yaw about z, then offset) into RouteSpec::waypoints.
  std::vector<Waypoint> waypoints;
  // True when the route returns to its first point at the end (loops).
  bool closed = false;
};

// A world of assets/worlds.
struct WorldInfo {
  std::vector<std::string> zones;           // zone names (`window: {in_zone: ...}`)
  std::map<std::string, RouteInfo> routes;  // route name -> route
  std::vector<std::string> materials;       // its MJCF's material names (LiDAR reflectivity kinds)
};

// One parameter of a degradation type: a number, a 3-vector [x, y, z] or a
// choice among names.
struct DegradationParamSpec {
  enum class Kind { kNumber, kVector3, kChoice };
  std::string name;
  // kNumber: the default (nullopt: the scenario must give it, unless the
  // parameter is in its type's one_of group).
  std::optional<double> default_value;
  double min = 0.0;  // inclusive bounds, in `unit` (kNumber; kVector3 per component)
  double max = 0.0;
  std::string unit;  // e.g. "1/m", "deg", "" for a fraction
  std::string description;
  Kind kind = Kind::kNumber;
  Eigen::Vector3d default_vector = Eigen::Vector3d::Zero();  // kVector3
  std::vector<std::string> choices = {};                     // kChoice; the first is the default
  bool integer = false;  // kNumber: a count, so a whole number
  // A parameter that applies only with some values of the type's choice
  // parameter `only_with` (e.g. radius_m with shape sphere or cylinder):
  // giving it with another value is an error, not silently ignored.
  std::string only_with = {};
  std::vector<std::string> only_with_values = {};
};

// One degradation type (`degradations[i].type`), registered by the module
// that implements it.
struct DegradationTypeSpec {
  std::string type;
  std::string description;
  std::vector<DegradationParamSpec> params;
  // Numeric parameters of which exactly one must be given (e.g. alpha_per_m
  // or visibility_m); empty: no such group.
  std::vector<std::string> one_of = {};
  // Rules across parameters; returns "" when the event is valid, else the
  // rule it breaks (the loader adds the file, line and path).
  std::function<std::string(const DegradationEvent&)> check = nullptr;
};

struct Catalog {
  std::map<std::string, WorldInfo> worlds;                     // world name -> world
  std::vector<std::string> platforms;                          // platform names
  std::map<std::string, std::vector<std::string>> platform_materials;  // platform -> its MJCF's material names
  std::map<std::string, sensors::ImuNoiseParams> imu_presets;  // preset id -> values
  std::map<std::string, sensors::LidarConfig> lidar_presets;   // preset id -> config
  std::map<std::string, sensors::CameraConfig> camera_presets;  // preset id -> config
  std::vector<estimator::EstimatorType> estimator_types;
  std::vector<DegradationTypeSpec> degradation_types;
  std::vector<std::string> metrics;  // names valid in `expect`
};

}  // namespace gauntlet::harness
