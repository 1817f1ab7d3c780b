#include "gauntlet/sim/world_info.h"

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include <yaml-cpp/yaml.h>

#include "gauntlet/core/error.h"

namespace gauntlet::sim {
namespace {

namespace fs = std::filesystem;

SourceLocation Where(const std::string& file, const YAML::Node& node) {
  const YAML::Mark mark = node.Mark();
  return {file, mark.line + 1, mark.column + 1};
}

YAML::Node Require(const std::string& file, const YAML::Node& map, const std::string& key,
                   const std::string& path) {
  if (!map[key]) {
    throw InputError(Where(file, map), path + "." + key, "", "missing required field");
  }
  return map[key];
}

Eigen::Vector3d ReadVec3(const std::string& file, const YAML::Node& node, const std::string& path) {
  if (!node.IsSequence() || node.size() != 3) {
    throw InputError(Where(file, node), path, YAML::Dump(node), "must be a list of 3 numbers");
  }
  return {node[0].as<double>(), node[1].as<double>(), node[2].as<double>()};
}

std::string Str(const YAML::Node& node, const std::string& fallback = "") {
  return node ? node.as<std::string>() : fallback;
}

}  // namespace

bool Zone::Contains(const Eigen::Vector3d& p) const {
  return (p.array() >= min.array()).all() && (p.array() <= max.array()).all();
}

std::string SourceRoot() {
  if (const char* env = std::getenv("GAUNTLET_ROOT"); env != nullptr && *env != '\0') return env;
  return GAUNTLET_SOURCE_ROOT;
}

std::vector<std::string> WorldNames() {
  std::vector<std::string> names;
  const fs::path dir = fs::path(SourceRoot()) / "assets" / "worlds";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".yaml") names.push_back(entry.path().stem().string());
  }
  std::sort(names.begin(), names.end());
  return names;
}

std::vector<std::string> PlatformNames() { return {"atv", "handheld", "quadrotor", "quadruped", "ugv"}; }

std::vector<std::string> MjcfMaterialNames(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path + ": cannot read the model file");
  std::stringstream text;
  text << in.rdbuf();
  // The bundled models are generated with one attribute list per element
  // and names in double quotes: <material name="office_drywall" .../>.
  static const std::regex kMaterial(R"re(<material\b[^>]*\bname="([^"]+)")re");
  std::vector<std::string> names;
  const std::string s = text.str();
  for (auto it = std::sregex_iterator(s.begin(), s.end(), kMaterial); it != std::sregex_iterator(); ++it) {
    names.push_back((*it)[1].str());
  }
  return names;
}

std::string PlatformMjcfPath(const std::string& platform) {
  return (fs::path(SourceRoot()) / "assets" / "platforms" / (platform + ".xml")).string();
}

WorldInfo LoadWorldInfo(const std::string& name) {
  const auto names = WorldNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string valid;
    for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
    throw InputError("world = " + name + ": unknown world; valid: " + valid);
  }
  const fs::path dir = fs::path(SourceRoot()) / "assets" / "worlds";
  const std::string file = (dir / (name + ".yaml")).string();
  WorldInfo info;
  info.name = name;
  info.mjcf_path = (dir / (name + ".xml")).string();
  info.materials = MjcfMaterialNames(info.mjcf_path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(file);
  } catch (const YAML::Exception& e) {
    throw InputError(SourceLocation{file, e.mark.line + 1, e.mark.column + 1}, "world sidecar", "",
                     e.msg);
  }
  try {
    info.description = Str(root["description"]);
    const YAML::Node bounds = Require(file, root, "bounds", "world");
    info.bounds_min = ReadVec3(file, Require(file, bounds, "min", "bounds"), "bounds.min");
    info.bounds_max = ReadVec3(file, Require(file, bounds, "max", "bounds"), "bounds.max");
    for (const auto& z : root["zones"]) {
      Zone zone;
      zone.name = Require(file, z, "name", "zones[]").as<std::string>();
      zone.description = Str(z["description"]);
      zone.min = ReadVec3(file, Require(file, z, "min", "zones[]"), "zones[].min");
      zone.max = ReadVec3(file, Require(file, z, "max", "zones[]"), "zones[].max");
      info.zones.push_back(zone);
    }
    for (const auto& r : root["routes"]) {
      NamedRoute route;
      route.name = Require(file, r, "name", "routes[]").as<std::string>();
      route.description = Str(r["description"]);
      route.closed = r["closed"] ? r["closed"].as<bool>() : false;
      for (const auto& p : r["platforms"]) route.platforms.push_back(p.as<std::string>());
      for (const auto& w : Require(file, r, "waypoints", "routes[]")) {
        if (!w.IsSequence() || w.size() < 4 || w.size() > 5) {
          throw InputError(Where(file, w), "routes." + route.name + ".waypoints[]", YAML::Dump(w),
                           "must be [x, y, z_floor, speed_mps] or [x, y, z_floor, speed_mps, dwell_s]");
        }
        RoutePoint point;
        point.p_W = {w[0].as<double>(), w[1].as<double>(), w[2].as<double>()};
        point.speed_mps = w[3].as<double>();
        point.dwell_s = w.size() == 5 ? w[4].as<double>() : 0.0;
        route.points.push_back(point);
      }
      info.routes.push_back(route);
    }
  } catch (const YAML::Exception& e) {
    throw InputError(SourceLocation{file, e.mark.line + 1, e.mark.column + 1}, "world sidecar", "",
                     e.msg);
  }
  return info;
}

}  // namespace gauntlet::sim
