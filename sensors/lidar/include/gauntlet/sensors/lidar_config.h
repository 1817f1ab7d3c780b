// Configuration of a ray-cast LiDAR (DESIGN §3): the scan pattern and its
// timing, range and intensity model, return mode, and the presets `vlp16`,
// `os1_64`, `os1_128` and `livox_rosette` a scenario starts from.
//
// Sensor frame S: x forward, y left, z up. Azimuth is atan2(y, x) in degrees
// (counter-clockwise seen from above, 0 = forward), elevation is the angle
// above the x-y plane. A spinning sensor turns clockwise seen from above, as
// Velodyne and Ouster units do, starting at the rear (azimuth 180°), so its
// scan seam lies behind it.
#pragma once

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gauntlet/core/error.h"

namespace gauntlet::sensors {

enum class ScanPattern {
  kSpinning,  // multi-beam, columns at uniform azimuth steps per revolution
  kRosette,   // non-repetitive rosette of one beam (Livox Mid-40 like)
};

// Which returns of a ray are reported (DESIGN §3, medium returns).
enum class ReturnMode {
  kStrongest,  // the strongest detected return
  kLast,       // the farthest detected return
  kDual,       // the strongest, and the other detected return when there is one
};

struct LidarConfig {
  std::string name = "lidar0";   // sensor name: random streams, recordings
  std::string preset = "os1_64";
  std::string mount = "lidar0";  // the platform's mount site
  ScanPattern pattern = ScanPattern::kSpinning;
  double rate_hz = 10.0;         // scans per second

  // Spinning: one elevation per beam, in ring order (ring = index), deg.
  std::vector<double> elevations_deg;
  int columns = 1024;                    // azimuth steps per revolution
  double beam_fire_interval_s = 0.0;     // s between consecutive beams of a column (0: all at once)

  // Rosette: points per second and the circular field of view.
  double rosette_points_per_s = 100000.0;
  double rosette_fov_deg = 38.4;         // full cone angle, deg

  double min_range_m = 0.5;              // m; nearer returns are discarded
  double max_range_m = 120.0;            // m; farther targets return nothing
  double range_noise_m = 0.015;          // m, 1σ Gaussian range noise

  // Intensity of a return, i = intensity_scale ρ cos θ / R² × (two-way
  // transmittance), quantised to integers 0-255. With the default a
  // target of ρ = 1 at normal incidence and 10 m reads 250.
  double intensity_scale = 25000.0;      // intensity units · m²
  // A return is detected when its received intensity plus receiver noise
  // (Gaussian, 1σ) reaches the threshold: P_d = Φ((i - threshold) / noise).
  double detection_threshold = 1.0;      // intensity units
  double receiver_noise = 0.25;          // intensity units, 1σ
  double medium_range_jitter_m = 0.1;    // m, 1σ extra range noise of medium returns
  ReturnMode return_mode = ReturnMode::kStrongest;
  double dropout_probability = 0.0;      // each ray lost at random with this probability

  // Reflectivity at the LiDAR's wavelength by material kind: a geom's
  // material name matches its longest '_'-separated suffix found here
  // (office_wood_floor -> wood_floor, calibration_box_target -> target);
  // geoms without a matching material get default_reflectivity. Presets
  // fill the table with typical 905 nm values; a scenario may override.
  std::map<std::string, double> reflectivity;
  double default_reflectivity = 0.5;

  // Rays per scan: elevations × columns (spinning) or points per scan (rosette).
  int RaysPerScan() const;
  // Throws InputError("file:line:col: <path>.<field> = value: rule") for an
  // invalid field; `path` is the config's place in the scenario.
  void Validate(const SourceLocation& where = {}, std::string_view path = "sensors.lidar") const;
};

// The preset names, sorted.
std::vector<std::string> LidarPresetNames();
// The preset's configuration; throws InputError listing the valid names.
LidarConfig LidarPreset(const std::string& preset);

}  // namespace gauntlet::sensors
