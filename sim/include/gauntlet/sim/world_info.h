// The bundled worlds and platforms: names, zones, routes and bounds, read
// from the world sidecar files assets/worlds/<name>.yaml.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/frames.h"
#include "gauntlet/sim/route.h"

namespace gauntlet::sim {

// An axis-aligned box of a world, in the world's asset frame.
struct Zone {
  std::string name;
  std::string description;
  Eigen::Vector3d min = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d max = Eigen::Vector3d::Zero();  // m
  // True when p (in the asset frame) lies inside the box.
  bool Contains(const Eigen::Vector3d& p) const;
};

// A named route of a world, in the world's asset frame.
struct NamedRoute {
  std::string name;
  std::string description;
  bool closed = false;
  std::vector<std::string> platforms;  // platforms able to follow it
  std::vector<RoutePoint> points;
};

struct WorldInfo {
  std::string name;
  std::string description;
  std::string mjcf_path;  // assets/worlds/<name>.xml
  Eigen::Vector3d bounds_min = Eigen::Vector3d::Zero();  // m, asset frame
  Eigen::Vector3d bounds_max = Eigen::Vector3d::Zero();  // m, asset frame
  std::vector<Zone> zones;
  std::vector<NamedRoute> routes;
  std::vector<std::string> materials;  // material names of the MJCF, in file order
};

// Root of assets/ and scenarios/: $GAUNTLET_ROOT when set, else the source tree.
std::string SourceRoot();

// Names of the bundled worlds, sorted.
std::vector<std::string> WorldNames();

// Reads assets/worlds/<name>.yaml. Throws InputError naming the file, line
// and field when the sidecar is malformed, or listing the valid worlds when
// the name is unknown.
WorldInfo LoadWorldInfo(const std::string& name);

// Names of the platforms, sorted.
std::vector<std::string> PlatformNames();

// The `name` of every <material> element of an MJCF file, in file order
// (assets/worlds/<name>.xml, assets/platforms/<name>.xml). Throws InputError
// when the file cannot be read.
std::vector<std::string> MjcfMaterialNames(const std::string& path);

// assets/platforms/<platform>.xml.
std::string PlatformMjcfPath(const std::string& platform);

}  // namespace gauntlet::sim
