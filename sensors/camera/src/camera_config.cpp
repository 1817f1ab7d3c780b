#include "gauntlet/sensors/camera_config.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>

namespace gauntlet::sensors {
namespace {

std::string Join(std::string_view path, std::string_view field) {
  return std::string(path) + "." + std::string(field);
}

double FovyFromFocal(double focal_px, int height) {
  return 2.0 * std::atan(0.5 * height / focal_px) * 180.0 / std::numbers::pi;
}

}  // namespace

double CameraConfig::LongestExposureS() const {
  // Auto-exposure's limit, which also bounds the `exposure` events of a
  // fixed-exposure camera.
  return std::max(auto_exposure_limits.max_exposure_s, fixed_exposure.exposure_s);
}

double CameraConfig::LatencyS() const {
  // Rows are exposed centred on the stamp over ±rolling_shutter_s / 2: the
  // last row's exposure ends half an exposure after that.
  return 0.5 * (LongestExposureS() + rolling_shutter_s);
}

void CameraConfig::Validate(const SourceLocation& where, std::string_view path) const {
  ValidateFields([&](std::string_view) { return where; }, path);
}

void CameraConfig::ValidateFields(const FieldLocator& at, std::string_view path) const {
  if (name.empty()) throw InputError(at("name"), Join(path, "name"), "\"\"", "must not be empty");
  if (stereo && (right_name.empty() || right_name == name)) {
    throw InputError(at("right_name"), Join(path, "right_name"), "\"" + right_name + "\"",
                     "must be a name other than the left camera's (" + name + ")");
  }
  CheckField(std::isfinite(rate_hz) && rate_hz > 0.0 && rate_hz <= 1000.0, at("rate_hz"), path, "rate_hz", rate_hz,
        "must be in (0, 1000]");
  const double period_ns = 1e9 / rate_hz;
  CheckField(std::abs(period_ns - std::round(period_ns)) < 1e-6, at("rate_hz"), path, "rate_hz", rate_hz,
        "1e9 / rate_hz must be a whole number of nanoseconds");
  try {
    intrinsics.Validate();
  } catch (const InputError& e) {
    // PinholeIntrinsics names its fields "camera.<field> = value: rule".
    const std::string text = e.what();
    const std::string rest = text.rfind("camera.", 0) == 0 ? text.substr(7) : text;
    const std::string field = rest.substr(0, rest.find(' '));
    throw InputError(FormatLocation(at(field)) + std::string(path) + "." + rest);
  }
  CheckField(channels == 1 || channels == 3, at("channels"), path, "channels", channels, "must be 1 (grey) or 3 (RGB)");
  if (stereo) {
    CheckField(std::isfinite(baseline_m) && baseline_m > 0.0 && baseline_m <= 10.0, at("baseline_m"), path, "baseline_m",
          baseline_m, "must be in (0, 10]");
  }
  for (const auto& [field, value] : {std::pair<const char*, double>{"k1", distortion.k1},
                                     {"k2", distortion.k2}, {"p1", distortion.p1}, {"p2", distortion.p2},
                                     {"k3", distortion.k3}}) {
    CheckField(std::isfinite(value) && std::abs(value) <= 10.0, at(std::string("distortion.") + field), path, std::string("distortion.") + field,
          value, "must be within [-10, 10]");
  }
  if (!distortion.none()) {
    // A lens that folds over inside the image (or needs too large a render)
    // is bad input, found here rather than when the run starts.
    try {
      const Distortion lens(intrinsics, distortion);
    } catch (const InputError& e) {
      throw InputError(at("distortion"), Join(path, "distortion"),
                       "[" + FormatNumber(distortion.k1) + ", " + FormatNumber(distortion.k2) + ", " + FormatNumber(distortion.p1) +
                           ", " + FormatNumber(distortion.p2) + ", " + FormatNumber(distortion.k3) + "]",
                       e.what());
    }
  }
  CheckField(sensor.reference_exposure_s > 0.0 && sensor.reference_exposure_s <= 1.0, at("reference_exposure_ms"), path,
        "reference_exposure_ms", sensor.reference_exposure_s * 1e3, "must be in (0, 1000]");
  CheckField(sensor.full_well_e >= 1.0, at("full_well_e"), path, "full_well_e", sensor.full_well_e, "must be >= 1");
  CheckField(sensor.read_noise >= 0.0 && sensor.read_noise <= 1.0, at("read_noise"), path, "read_noise", sensor.read_noise,
        "must be in [0, 1] (full-scale units)");
  CheckField(sensor.gamma >= 0.1 && sensor.gamma <= 10.0, at("gamma"), path, "gamma", sensor.gamma, "must be in [0.1, 10]");
  const AutoExposureLimits& ae = auto_exposure_limits;
  CheckField(ae.target > 0.0 && ae.target < 1.0, at("exposure.target"), path, "exposure.target", ae.target, "must be in (0, 1)");
  CheckField(ae.min_exposure_s > 0.0, at("exposure.min_exposure_ms"), path, "exposure.min_exposure_ms", ae.min_exposure_s * 1e3, "must be > 0");
  CheckField(ae.max_exposure_s >= ae.min_exposure_s, at("exposure.max_exposure_ms"), path, "exposure.max_exposure_ms", ae.max_exposure_s * 1e3,
        "must be >= exposure.min_exposure_ms (" + FormatNumber(ae.min_exposure_s * 1e3) + ")");
  CheckField(ae.max_exposure_s <= 1.0 / rate_hz, at("exposure.max_exposure_ms"), path, "exposure.max_exposure_ms", ae.max_exposure_s * 1e3,
        "must fit in the frame period (" + FormatNumber(1e3 / rate_hz) + " ms)");
  CheckField(ae.max_gain >= 1.0 && ae.max_gain <= 1024.0, at("exposure.max_gain"), path, "exposure.max_gain", ae.max_gain,
        "must be in [1, 1024]");
  CheckField(ae.damping > 0.0 && ae.damping <= 1.0, at("exposure.damping"), path, "exposure.damping", ae.damping, "must be in (0, 1]");
  CheckField(fixed_exposure.exposure_s > 0.0 && fixed_exposure.exposure_s <= 1.0 / rate_hz, at("exposure.exposure_ms"), path,
        "exposure.exposure_ms", fixed_exposure.exposure_s * 1e3,
        "must be in (0, frame period = " + FormatNumber(1e3 / rate_hz) + " ms]");
  CheckField(fixed_exposure.gain >= 1.0 && fixed_exposure.gain <= 1024.0, at("exposure.gain"), path, "exposure.gain",
        fixed_exposure.gain, "must be in [1, 1024]");
  CheckField(max_subframes >= 1 && max_subframes <= 64, at("max_subframes"), path, "max_subframes", max_subframes,
        "must be in [1, 64]");
  CheckField(rolling_shutter_s >= 0.0 && rolling_shutter_s < 1.0 / rate_hz, at("rolling_shutter_ms"), path, "rolling_shutter_ms",
        rolling_shutter_s * 1e3, "must be in [0, frame period)");
  CheckField(rolling_shutter_bands >= 2 && rolling_shutter_bands <= intrinsics.height, at("rolling_shutter_bands"), path,
        "rolling_shutter_bands", rolling_shutter_bands, "must be in [2, height = " + std::to_string(intrinsics.height) + "]");
  CheckField(airlight >= 0.0 && airlight <= 10.0, at("airlight"), path, "airlight", airlight, "must be in [0, 10]");
  CheckField(frame_drop_probability >= 0.0 && frame_drop_probability <= 1.0, at("frame_drop_probability"), path, "frame_drop_probability",
        frame_drop_probability, "must be in [0, 1]");
}

Pose CameraInSite() {
  // z_C = x_S, x_C = -y_S, y_C = -z_S.
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d(0, -1, 0);
  R.col(1) = Eigen::Vector3d(0, 0, -1);
  R.col(2) = Eigen::Vector3d(1, 0, 0);
  return MakePose(R, Eigen::Vector3d::Zero());
}

std::vector<std::string> CameraPresetNames() { return {"mono_640x480", "stereo_640x480", "stereo_752x480"}; }

CameraConfig CameraPreset(const std::string& preset) {
  CameraConfig c;
  c.preset = preset;
  if (preset == "mono_640x480") {
    // A global-shutter machine-vision camera: 640 x 480 grey, 60° vertical
    // field of view, 20 Hz.
    c.intrinsics = {640, 480, 60.0, 0.05, 200.0};
  } else if (preset == "stereo_640x480") {
    // The same pair on a 12 cm baseline.
    c.intrinsics = {640, 480, 60.0, 0.05, 200.0};
    c.stereo = true;
    c.baseline_m = 0.12;
  } else if (preset == "stereo_752x480") {
    // EuRoC's MT9V034 pair (Burri et al. 2016): 752 x 480 grey, fy 457.3 px,
    // 11 cm baseline, 20 Hz, the radial-tangential distortion of its cam0.
    c.intrinsics = {752, 480, FovyFromFocal(457.296, 480), 0.05, 200.0};
    c.stereo = true;
    c.baseline_m = 0.110;
    c.distortion = {-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05, 0.0};
  } else {
    std::string names;
    for (const auto& name : CameraPresetNames()) names += (names.empty() ? "" : ", ") + name;
    throw InputError("camera preset = " + preset + ": unknown; valid: " + names);
  }
  return c;
}

}  // namespace gauntlet::sensors
