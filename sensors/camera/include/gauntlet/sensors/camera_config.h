// Configuration of a camera or a stereo pair (DESIGN §3): resolution and
// field of view, rate, lens distortion, grey or RGB, the sensor's exposure,
// noise and gamma, motion blur and rolling shutter, and the presets
// `mono_640x480`, `stereo_640x480` and `stereo_752x480` a scenario starts
// from.
//
// Camera frame C (OpenCV's): x right, y down, z along the optical axis. The
// platform's mount site is taken with its x axis forward, y left, z up (as
// every mount site); the camera looks along the site's x axis with the image
// upright (C = site rotated so z_C = x_site, x_C = -y_site, y_C = -z_site).
// The right camera of a stereo pair sits `baseline_m` along +x_C of the left.
#pragma once

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "gauntlet/core/error.h"
#include "gauntlet/core/frames.h"
#include "gauntlet/sensors/camera_image.h"
#include "gauntlet/sensors/camera_renderer.h"

namespace gauntlet::sensors {

struct CameraConfig {
  std::string name = "cam0";        // left / mono stream: random streams, recordings
  std::string right_name = "cam1";  // right stream of a stereo pair
  std::string preset = "mono_640x480";
  std::string mount = "cam0";       // the platform's mount site
  double rate_hz = 20.0;            // frames per second
  PinholeIntrinsics intrinsics;     // of the output image (before distortion is applied)
  DistortionCoefficients distortion;
  bool stereo = false;
  double baseline_m = 0.11;         // m, left to right along +x_C
  int channels = 1;                 // 1 grey, 3 RGB

  SensorModel sensor;
  bool auto_exposure = true;
  AutoExposureLimits auto_exposure_limits;
  ExposureSetting fixed_exposure;   // when auto_exposure is off; also the start of auto-exposure

  // Motion blur: each frame integrates sub-frame renders over its exposure
  // time, one per 2 px the image moves during it (predicted from the pose
  // change and the last frame's depth), up to this many. 1 = no blur.
  int max_subframes = 8;
  // Rolling shutter: rows are exposed one after another over this time, top
  // first (0 = global shutter). Rendered in bands of rows.
  double rolling_shutter_s = 0.0;
  int rolling_shutter_bands = 16;

  // Light of the medium (airlight of Koschmieder's law), linear, per channel,
  // at the scene's nominal light level.
  double airlight = 0.6;
  // Frames lost at random (on top of `frame_drop` events).
  double frame_drop_probability = 0.0;

  // The longest exposure the camera takes: max_exposure_s, or the fixed
  // exposure when longer.
  double LongestExposureS() const;
  // The time from a frame's stamp (mid-exposure) to its delivery: half the
  // longest exposure plus half the rolling-shutter readout (rows are exposed
  // centred on the stamp).
  double LatencyS() const;
  // Throws InputError("file:line:col: <path>.<field> = value: rule").
  void Validate(const SourceLocation& where = {}, std::string_view path = "sensors.camera") const;
  // The same, with each field's own location: `at` maps a field's path under
  // the camera ("rate_hz", "exposure.max_exposure_ms", "distortion") to where
  // the file writes it (the camera's own location when the file does not).
  using FieldLocator = std::function<SourceLocation(std::string_view field)>;
  void ValidateFields(const FieldLocator& at, std::string_view path) const;
};

// The left camera's frame C in its mount site's frame (the rotation of the
// file comment, no offset).
Pose CameraInSite();

// The preset names, sorted.
std::vector<std::string> CameraPresetNames();
// The preset's configuration; throws InputError listing the valid names.
CameraConfig CameraPreset(const std::string& preset);

}  // namespace gauntlet::sensors
