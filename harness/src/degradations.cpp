#include "degradations.h"

#include <cmath>
#include <limits>

#include "gauntlet/core/error.h"
#include "gauntlet/harness/runner.h"

namespace gauntlet::harness {
namespace {

using Kind = DegradationParamSpec::Kind;

constexpr double kBig = 1e6;

DegradationParamSpec Number(const std::string& name, std::optional<double> value, double lo, double hi,
                            const std::string& unit, const std::string& description) {
  DegradationParamSpec p;
  p.name = name;
  p.default_value = value;
  p.min = lo;
  p.max = hi;
  p.unit = unit;
  p.description = description;
  return p;
}

DegradationParamSpec Vector(const std::string& name, const Eigen::Vector3d& value, double lo, double hi,
                            const std::string& unit, const std::string& description) {
  DegradationParamSpec p = Number(name, std::nullopt, lo, hi, unit, description);
  p.kind = Kind::kVector3;
  p.default_vector = value;
  return p;
}

DegradationParamSpec Choice(const std::string& name, std::vector<std::string> choices,
                            const std::string& description) {
  DegradationParamSpec p;
  p.name = name;
  p.kind = Kind::kChoice;
  p.choices = std::move(choices);
  p.description = description;
  return p;
}

// The parameters of a medium volume; `shapes` lists the default shape first.
std::vector<DegradationParamSpec> MediumParams(std::vector<std::string> shapes) {
  return {
      Choice("shape", std::move(shapes), "volume shape (cylinder axis vertical)"),
      Vector("center_m", Eigen::Vector3d::Zero(), -kBig, kBig, "m", "centre in the world frame at from_s"),
      Vector("size_m", Eigen::Vector3d(10.0, 10.0, 4.0), 1e-3, kBig, "m", "box: full size along x, y, z"),
      Number("radius_m", 2.0, 1e-3, kBig, "m", "sphere and cylinder radius"),
      Number("height_m", 3.0, 1e-3, kBig, "m", "cylinder height"),
      Number("alpha_per_m", std::nullopt, 0.0, 100.0, "1/m", "extinction coefficient at 550 nm at full density"),
      Number("visibility_m", std::nullopt, 0.01, kBig, "m",
             "meteorological optical range at full density, ln 20 / alpha"),
      Number("falloff_m", 0.0, 0.0, kBig, "m", "density rises from 0 at the edge to full this far inside"),
      Number("ramp_in_s", 0.0, 0.0, kBig, "s", "density rises linearly from 0 over this time after from_s"),
      Number("ramp_out_s", 0.0, 0.0, kBig, "s", "density falls linearly to 0 over this time before to_s"),
      Vector("wind_mps", Eigen::Vector3d::Zero(), -100.0, 100.0, "m/s", "the volume drifts with this velocity"),
  };
}

std::vector<DegradationParamSpec> SectorParams() {
  return {
      Number("az_from_deg", -180.0, -360.0, 360.0, "deg",
             "sector start, azimuth in the sensor frame (0 forward, counter-clockwise)"),
      Number("az_to_deg", 180.0, -360.0, 360.0, "deg", "sector end (counter-clockwise from az_from_deg)"),
      Number("el_from_deg", -90.0, -90.0, 90.0, "deg", "lowest elevation covered"),
      Number("el_to_deg", 90.0, -90.0, 90.0, "deg", "highest elevation covered"),
  };
}

sensors::LidarSector SectorOf(const DegradationEvent& e) {
  return {e.params.at("az_from_deg"), e.params.at("az_to_deg"), e.params.at("el_from_deg"),
          e.params.at("el_to_deg")};
}

bool Active(const DegradationEvent& e, double t_s) { return t_s >= e.from_s && t_s < e.to_s; }

// Cross-field rules of a medium event, checked by the loader.
std::string CheckMedium(const DegradationEvent& event) {
  try {
    MediumVolumeOf(event).Validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::string CheckSector(const DegradationEvent& event) {
  if (event.params.at("el_to_deg") <= event.params.at("el_from_deg")) {
    return "el_to_deg must be > el_from_deg";
  }
  const double span = event.params.at("az_to_deg") - event.params.at("az_from_deg");
  if (std::remainder(span, 360.0) == 0.0 && span != 360.0) {
    return "az_to_deg must differ from az_from_deg (mod 360); the whole circle is -180 to 180";
  }
  return "";
}

}  // namespace

std::vector<DegradationTypeSpec> DegradationTypes() {
  std::vector<DegradationTypeSpec> types;
  types.push_back({"imu_noise_scale",
                   "vibration: the IMU's white-noise densities multiplied by `factor` while active",
                   {Number("factor", std::nullopt, 0.0, 100.0, "", "multiplier of the white-noise densities")},
                   {},
                   nullptr});
  auto smoke_params = MediumParams({"box", "sphere", "cylinder", "everywhere"});
  smoke_params.push_back(Choice("material", {"smoke", "dust"},
                                "smoke: extinction scales with wavelength as fog; dust: independent of it"));
  types.push_back({"smoke",
                   "a smoke or dust volume (participating medium seen by every sensor)",
                   smoke_params,
                   {"alpha_per_m", "visibility_m"},
                   CheckMedium});
  types.push_back({"fog",
                   "fog: a medium filling all space by default, or a volume",
                   MediumParams({"everywhere", "box", "sphere", "cylinder"}),
                   {"alpha_per_m", "visibility_m"},
                   CheckMedium});
  auto mask = SectorParams();
  mask.push_back(Number("range_m", 0.2, 0.0, 10.0, "m",
                        "distance of the cover from the optical centre; nearer than the min range "
                        "gives no return"));
  mask.push_back(Number("reflectivity", 0.8, 0.0, 1.0, "", "reflectivity of the cover's inner face"));
  types.push_back({"lidar_mask", "a cover over a sector of every LiDAR's aperture", mask, {}, CheckSector});
  auto dirt = SectorParams();
  dirt.push_back(Number("transmission", std::nullopt, 0.0, 1.0, "",
                        "one-way transmission of the dirty window (returns scale by its square)"));
  types.push_back({"lidar_dirt", "dirt on a sector of every LiDAR's window", dirt, {}, CheckSector});
  types.push_back({"lidar_blackout",
                   "every LiDAR loses its rays: all (probability 1) or at random",
                   {Number("probability", 1.0, 0.0, 1.0, "", "probability that a ray is lost")},
                   {},
                   nullptr});
  return types;
}

double ImuNoiseScaleAt(const Scenario& scenario, double t_s) {
  double scale = 1.0;
  for (const auto& event : scenario.degradations) {
    if (event.type == "imu_noise_scale" && Active(event, t_s)) scale *= event.params.at("factor");
  }
  return scale;
}

sensors::MediumVolume MediumVolumeOf(const DegradationEvent& e) {
  sensors::MediumVolume v;
  v.name = e.name;
  const std::string& material = e.choices.count("material") ? e.choices.at("material") : e.type;
  v.kind = material == "dust" ? sensors::MediumKind::kDust
           : material == "fog" ? sensors::MediumKind::kFog
                               : sensors::MediumKind::kSmoke;
  const std::string& shape = e.choices.at("shape");
  v.shape = shape == "box"      ? sensors::VolumeShape::kBox
            : shape == "sphere" ? sensors::VolumeShape::kSphere
            : shape == "cylinder" ? sensors::VolumeShape::kCylinder
                                  : sensors::VolumeShape::kEverywhere;
  v.center_W = e.vectors.at("center_m");
  v.half_extents_m = 0.5 * e.vectors.at("size_m");
  v.radius_m = e.params.at("radius_m");
  v.half_height_m = 0.5 * e.params.at("height_m");
  v.alpha_550_per_m = e.params.count("alpha_per_m") ? e.params.at("alpha_per_m")
                                                    : sensors::AlphaFromVisibility(e.params.at("visibility_m"));
  v.falloff_m = e.params.at("falloff_m");
  v.from = FromSeconds(e.from_s);
  v.to = FromSeconds(e.to_s);
  v.ramp_in_s = e.params.at("ramp_in_s");
  v.ramp_out_s = e.params.at("ramp_out_s");
  v.wind_mps_W = e.vectors.at("wind_mps");
  return v;
}

sensors::Medium BuildMedium(const Scenario& scenario) {
  std::vector<sensors::MediumVolume> volumes;
  for (const auto& e : scenario.degradations) {
    if (e.type == "smoke" || e.type == "fog") volumes.push_back(MediumVolumeOf(e));
  }
  return sensors::Medium(std::move(volumes));
}

sensors::LidarOcclusionSchedule LidarOcclusionScheduleOf(const Scenario& scenario) {
  sensors::LidarOcclusionSchedule schedule;
  for (const auto& e : scenario.degradations) {
    sensors::LidarOcclusion o;
    if (e.type == "lidar_mask") {
      o.covers.push_back({SectorOf(e), e.params.at("range_m"), e.params.at("reflectivity")});
    } else if (e.type == "lidar_dirt") {
      o.dirt.push_back({SectorOf(e), e.params.at("transmission")});
    } else if (e.type == "lidar_blackout") {
      o.dropout_probability = e.params.at("probability");
    } else {
      continue;
    }
    schedule.entries.push_back({FromSeconds(e.from_s), FromSeconds(e.to_s), std::move(o)});
  }
  return schedule;
}

}  // namespace gauntlet::harness
