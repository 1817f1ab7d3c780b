#include "degradations.h"

#include <algorithm>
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

DegradationParamSpec Integer(const std::string& name, double value, double lo, double hi,
                             const std::string& description) {
  DegradationParamSpec p = Number(name, value, lo, hi, "", description);
  p.integer = true;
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

// `p`, applying only where the choice `choice` takes one of `values`.
DegradationParamSpec OnlyWith(DegradationParamSpec p, const std::string& choice, std::vector<std::string> values) {
  p.only_with = choice;
  p.only_with_values = std::move(values);
  return p;
}

// The parameters of a medium volume; `shapes` lists the default shape first.
std::vector<DegradationParamSpec> MediumParams(std::vector<std::string> shapes) {
  const std::vector<std::string> volumes = {"box", "sphere", "cylinder"};
  return {
      Choice("shape", std::move(shapes), "volume shape (cylinder axis vertical)"),
      OnlyWith(Vector("center_m", Eigen::Vector3d::Zero(), -kBig, kBig, "m", "centre in the world frame at from_s"),
               "shape", volumes),
      OnlyWith(Vector("size_m", Eigen::Vector3d(10.0, 10.0, 4.0), 1e-3, kBig, "m", "box: full size along x, y, z"),
               "shape", {"box"}),
      OnlyWith(Number("radius_m", 2.0, 1e-3, kBig, "m", "sphere and cylinder radius"), "shape",
               {"sphere", "cylinder"}),
      OnlyWith(Number("height_m", 3.0, 1e-3, kBig, "m", "cylinder height"), "shape", {"cylinder"}),
      Number("alpha_per_m", std::nullopt, 0.0, 100.0, "1/m", "extinction coefficient at 550 nm at full density"),
      // ln 20 / 0.03 m = 99.9 1/m: the densest medium alpha_per_m allows.
      Number("visibility_m", std::nullopt, 0.03, kBig, "m",
             "meteorological optical range at full density, ln 20 / alpha"),
      OnlyWith(Number("falloff_m", 0.0, 0.0, kBig, "m", "density rises from 0 at the edge to full this far inside"),
               "shape", volumes),
      Number("ramp_in_s", 0.0, 0.0, kBig, "s", "density rises linearly from 0 over this time after from_s"),
      Number("ramp_out_s", 0.0, 0.0, kBig, "s", "density falls linearly to 0 over this time before to_s"),
      OnlyWith(Vector("wind_mps", Eigen::Vector3d::Zero(), -100.0, 100.0, "m/s", "the volume drifts with this velocity"),
               "shape", volumes),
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
  const double el_from = event.params.at("el_from_deg"), el_to = event.params.at("el_to_deg");
  if (el_to <= el_from) {
    return "el_to_deg = " + FormatNumber(el_to) + " must be > el_from_deg = " + FormatNumber(el_from);
  }
  const double az_from = event.params.at("az_from_deg"), az_to = event.params.at("az_to_deg");
  const double span = az_to - az_from;
  if (std::remainder(span, 360.0) == 0.0 && span != 360.0) {
    return "az_to_deg = " + FormatNumber(az_to) + " must differ from az_from_deg = " + FormatNumber(az_from) +
           " (mod 360); the whole circle is -180 to 180";
  }
  return "";
}

std::vector<DegradationParamSpec> RampParams() {
  return {
      Number("ramp_in_s", 0.0, 0.0, kBig, "s", "the change grows linearly from none over this time after from_s"),
      Number("ramp_out_s", 0.0, 0.0, kBig, "s", "the change fades linearly to none over this time before to_s"),
  };
}

// How much of an event's change holds at t: 0 outside [from, to), rising
// over ramp_in_s and falling over ramp_out_s.
double Strength(const DegradationEvent& e, double t_s) {
  if (!Active(e, t_s)) return 0.0;
  double f = 1.0;
  const double in = e.params.count("ramp_in_s") ? e.params.at("ramp_in_s") : 0.0;
  const double out = e.params.count("ramp_out_s") ? e.params.at("ramp_out_s") : 0.0;
  if (in > 0.0) f = std::min(f, (t_s - e.from_s) / in);
  if (out > 0.0) f = std::min(f, (e.to_s - t_s) / out);
  return std::clamp(f, 0.0, 1.0);
}

std::string CheckRamps(const DegradationEvent& e) {
  if (e.params.at("ramp_in_s") + e.params.at("ramp_out_s") > e.to_s - e.from_s + 1e-9) {
    return "ramp_in_s + ramp_out_s must not exceed the event's duration (" + std::to_string(e.to_s - e.from_s) +
           " s)";
  }
  return "";
}

std::string CheckGlare(const DegradationEvent& e) {
  if (e.choices.at("source") == "sun" && e.vectors.at("position_m").norm() == 0.0) {
    return "a sun glare's position_m is the direction towards the sun: it must not be zero";
  }
  return "";
}

std::string CheckCameraMask(const DegradationEvent& e) {
  if (e.choices.at("shape") == "rect" &&
      (e.params.at("u1") <= e.params.at("u0") || e.params.at("v1") <= e.params.at("v0"))) {
    return "a rect needs u1 > u0 and v1 > v0 (image fractions)";
  }
  return "";
}

std::string CheckDirt(const DegradationEvent& e) {
  if (e.params.at("radius_max") < e.params.at("radius_min")) return "radius_max must be >= radius_min";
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
  // Cameras.
  auto lighting = RampParams();
  lighting.insert(lighting.begin(), Number("level", std::nullopt, 0.0, 10.0, "",
                                           "the scene's light scaled by this factor (linear light, as dimming every lamp alike)"));
  types.push_back({"lighting", "the scene's light dimmed or brightened (seen by every camera)", lighting, {},
                   CheckRamps});
  auto darkness = RampParams();
  darkness.insert(darkness.begin(),
                  {Choice("region", {"everywhere", "box"}, "everywhere: all lights; box: surfaces inside go unlit"),
                   OnlyWith(Vector("center_m", Eigen::Vector3d::Zero(), -kBig, kBig, "m", "box centre in the world frame"),
                            "region", {"box"}),
                   OnlyWith(Vector("size_m", Eigen::Vector3d(10.0, 10.0, 4.0), 1e-3, kBig, "m",
                                   "box: full size along x, y, z"),
                            "region", {"box"}),
                   Number("level", 0.02, 0.0, 1.0, "", "light left in the dark (fraction)"),
                   OnlyWith(Number("falloff_m", 0.5, 0.0, kBig, "m", "box: light returns linearly over this distance outside"),
                            "region", {"box"})});
  types.push_back({"darkness", "darkness everywhere or in a region of the world (every camera)", darkness, {},
                   CheckRamps});
  types.push_back({"glare",
                   "a bright source (a lamp, or the sun along a direction) dazzling every camera that sees it",
                   {Choice("source", {"point", "sun"}, "point: a lamp at position_m; sun: at infinity along position_m"),
                    Vector("position_m", Eigen::Vector3d(0.0, 0.0, 2.0), -kBig, kBig, "m",
                           "lamp position in the world frame, or the direction towards the sun"),
                    Number("intensity", 4.0, 0.0, 1000.0, "", "linear light at the source's image point (1 fills the sensor)"),
                    Number("radius_px", 20.0, 0.1, 10000.0, "px", "glare falls to half at this image distance"),
                    Number("ghost_gain", 0.15, 0.0, 10.0, "", "lens-flare ghost's peak relative to the source's")},
                   {},
                   CheckGlare});
  types.push_back({"camera_mask",
                   "an occluder on every camera's lens (tape, a finger, a cover)",
                   {Choice("shape", {"rect", "circle"}, "occluder shape in the image"),
                    OnlyWith(Number("u0", 0.0, 0.0, 1.0, "", "rect: left edge, fraction of the width"), "shape", {"rect"}),
                    OnlyWith(Number("v0", 0.0, 0.0, 1.0, "", "rect: top edge, fraction of the height"), "shape", {"rect"}),
                    OnlyWith(Number("u1", 1.0, 0.0, 1.0, "", "rect: right edge"), "shape", {"rect"}),
                    OnlyWith(Number("v1", 1.0, 0.0, 1.0, "", "rect: bottom edge"), "shape", {"rect"}),
                    OnlyWith(Number("center_u", 0.5, 0.0, 1.0, "", "circle: centre, fraction of the width"), "shape",
                             {"circle"}),
                    OnlyWith(Number("center_v", 0.5, 0.0, 1.0, "", "circle: centre, fraction of the height"), "shape",
                             {"circle"}),
                    OnlyWith(Number("radius", 0.2, 1e-3, 2.0, "", "circle: radius, fraction of the height"), "shape",
                             {"circle"}),
                    Number("opacity", 1.0, 0.0, 1.0, "", "light blocked inside"),
                    Number("softness", 0.02, 0.0, 1.0, "", "out-of-focus edge width, fraction of the height")},
                   {},
                   CheckCameraMask});
  types.push_back({"camera_dirt",
                   "dirt on every camera's lens: soft blobs placed by the seed",
                   {Integer("count", 20.0, 1.0, 1000.0, "number of blobs"),
                    Number("opacity", 0.5, 0.0, 1.0, "", "light blocked at a blob's centre"),
                    Number("radius_min", 0.02, 0.001, 1.0, "", "smallest blob radius, fraction of the height"),
                    Number("radius_max", 0.08, 0.001, 1.0, "", "largest blob radius")},
                   {},
                   CheckDirt});
  types.push_back({"camera_blackout", "every camera's lens fully covered: black frames", {}, {}, nullptr});
  types.push_back({"frame_drop",
                   "camera frames lost (none delivered) or frozen (the last frame repeated)",
                   {Number("probability", 1.0, 0.0, 1.0, "", "probability that a frame is affected"),
                    Choice("mode", {"drop", "freeze"}, "drop: not delivered; freeze: the last frame again")},
                   {},
                   nullptr});
  types.push_back({"exposure",
                   "every camera's exposure fixed (auto-exposure off) while active",
                   {Number("exposure_ms", std::nullopt, 0.001, 1000.0, "ms", "exposure time"),
                    Number("gain", 1.0, 1.0, 1024.0, "", "analogue gain")},
                   {},
                   nullptr});
  return types;
}

sensors::CameraConditions CameraConditionsAt(const Scenario& scenario, double t_s) {
  sensors::CameraConditions c;
  double freeze_probability = 0.0;
  for (const auto& e : scenario.degradations) {
    if (!Active(e, t_s)) continue;
    const double strength = Strength(e, t_s);
    if (e.type == "lighting") {
      c.light_level *= 1.0 + strength * (e.params.at("level") - 1.0);
    } else if (e.type == "darkness") {
      const double level = 1.0 + strength * (e.params.at("level") - 1.0);
      if (e.choices.at("region") == "everywhere") {
        c.light_level *= level;
      } else {
        const Eigen::Vector3d half = 0.5 * e.vectors.at("size_m");
        c.dark_regions.push_back({e.vectors.at("center_m") - half, e.vectors.at("center_m") + half, level,
                                  e.params.at("falloff_m")});
      }
    } else if (e.type == "glare") {
      sensors::GlareSource g;
      g.position_W = e.vectors.at("position_m");
      g.at_infinity = e.choices.at("source") == "sun";
      g.intensity = e.params.at("intensity");
      g.radius_px = e.params.at("radius_px");
      g.ghost_gain = e.params.at("ghost_gain");
      c.glare.push_back(g);
    } else if (e.type == "camera_mask") {
      sensors::LensMask m;
      m.shape = e.choices.at("shape") == "rect" ? sensors::LensMask::Shape::kRect : sensors::LensMask::Shape::kCircle;
      m.u0 = e.params.at("u0");
      m.v0 = e.params.at("v0");
      m.u1 = e.params.at("u1");
      m.v1 = e.params.at("v1");
      m.cu = e.params.at("center_u");
      m.cv = e.params.at("center_v");
      m.radius = e.params.at("radius");
      m.opacity = e.params.at("opacity");
      m.softness = e.params.at("softness");
      c.masks.push_back(m);
    } else if (e.type == "camera_dirt") {
      c.dirt.count += static_cast<int>(std::lround(e.params.at("count")));
      c.dirt.opacity = e.params.at("opacity");
      c.dirt.radius_min = e.params.at("radius_min");
      c.dirt.radius_max = e.params.at("radius_max");
    } else if (e.type == "camera_blackout") {
      c.blackout = true;
    } else if (e.type == "frame_drop") {
      double& p = e.choices.at("mode") == "drop" ? c.drop_probability : freeze_probability;
      p = 1.0 - (1.0 - p) * (1.0 - e.params.at("probability"));
    } else if (e.type == "exposure") {
      c.exposure = sensors::ExposureSetting{e.params.at("exposure_ms") * 1e-3, e.params.at("gain")};
    }
  }
  c.freeze_probability = freeze_probability;
  return c;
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
