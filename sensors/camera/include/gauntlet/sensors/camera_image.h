// Image formation after the render (DESIGN §3, camera): everything a camera
// does to the light between the scene and the 8-bit pixels, as pure functions
// on linear-light images. The camera sensor (camera.h) calls them in this
// order for each exposure:
//
//   LinearFromRender   the render's sRGB 8-bit values to linear light
//   ApplyDarkness      surfaces inside unlit regions lose their light
//   ApplyHaze          Koschmieder I = J t + A (1 - t), t = exp(-∫α ds) along
//                      each pixel's ray length (not its z depth)
//   ApplyGlare         veiling glare and a ghost from bright sources in view
//   Distortion         radial-tangential lens distortion by remap
//   ApplyLensMasks     occluders on the lens and dirt, as transmission
//   Expose             exposure time and gain, Poisson-Gaussian noise in
//                      linear intensity, saturation, gamma, 8-bit quantisation
//
// Linear light is relative: 1.0 is the scene value that fills the sensor at
// the reference exposure and unit gain. Images are row-major from the
// top-left pixel; channels are interleaved (RGB) or one (grey).
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "gauntlet/core/frames.h"
#include "gauntlet/core/rng.h"
#include "gauntlet/sensors/camera_renderer.h"
#include "gauntlet/sensors/medium.h"

namespace gauntlet::sensors {

// A linear-light image, float per channel.
struct LinearImage {
  int width = 0;
  int height = 0;
  int channels = 3;        // 3 RGB or 1 grey
  std::vector<float> v;    // width * height * channels values

  void Resize(int w, int h, int c);  // keeps the allocation when it fits
  float& at(int row, int col, int channel) {
    return v[(static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)) *
                 static_cast<std::size_t>(channels) +
             static_cast<std::size_t>(channel)];
  }
  float at(int row, int col, int channel) const {
    return v[(static_cast<std::size_t>(row) * static_cast<std::size_t>(width) + static_cast<std::size_t>(col)) *
                 static_cast<std::size_t>(channels) +
             static_cast<std::size_t>(channel)];
  }
};

// The render's 8-bit sRGB (IEC 61966-2-1 transfer curve) to linear light,
// times `scale`. out = 3 channels of the render's size.
void LinearFromRender(const RenderedImage& render, float scale, LinearImage& out);

// out += weight * in, element by element (same shape; out is resized and
// zeroed when its shape differs). Sub-frame integration for motion blur.
void Accumulate(const LinearImage& in, float weight, LinearImage& out);

// Per-pixel ray geometry of a pinhole camera: the unit direction in C of the
// ray through each pixel centre, and the ratio ray length / z depth.
class PixelRays {
 public:
  explicit PixelRays(const PinholeIntrinsics& k);
  const Eigen::Vector3f& dir_C(int row, int col) const;  // unit
  float length_per_depth(int row, int col) const;        // |ray| / z ≥ 1
  int width() const { return width_; }
  int height() const { return height_; }

 private:
  int width_ = 0;
  int height_ = 0;
  std::vector<Eigen::Vector3f> dir_C_;
  std::vector<float> length_per_depth_;
};

// A region of the world whose surfaces are unlit: the light of a pixel whose
// surface point (from depth) lies inside the axis-aligned box is multiplied by
// `level`, blended linearly to 1 over `falloff_m` outside the box's faces.
struct DarkRegion {
  Eigen::Vector3d min_W = Eigen::Vector3d::Zero();  // m
  Eigen::Vector3d max_W = Eigen::Vector3d::Zero();  // m
  double level = 0.0;       // light factor inside, in [0, 1]
  double falloff_m = 0.0;   // m, ≥ 0
};
void ApplyDarkness(const std::vector<DarkRegion>& regions, const Pose& X_WC, const PixelRays& rays,
                   const std::vector<float>& depth_m, LinearImage& image);

// Koschmieder haze: I = J t + A (1 - t), t = exp(-OpticalDepth) along the
// pixel's ray from the camera centre to its surface (ray length = z depth ×
// length_per_depth; pixels with infinite depth integrate to `max_range_m`),
// at `wavelength_nm` (550 for a visible camera). `airlight` is the linear
// light of the medium lit by the scene (per channel; grey images use [0]).
// When `transmittance` is given it receives t per pixel.
void ApplyHaze(const MediumState& medium, const Pose& X_WC, const PixelRays& rays,
               const std::vector<float>& depth_m, const Eigen::Vector3f& airlight, double wavelength_nm,
               double max_range_m, LinearImage& image, std::vector<float>* transmittance = nullptr);

// A bright source (a lamp, the sun through a door): when it projects inside
// the image (z_C > 0) and is in view, it adds veiling glare
// L = intensity T / (1 + (d/r0)^2) at pixel distance d from its image point,
// r0 = `radius_px`, and a fainter ghost (lens flare) mirrored through the
// principal point with `ghost_gain`. In view: the depth at its image point
// (z per pixel, non-finite where nothing was hit) is no nearer than the
// source, and a source at infinity (`position_W` a direction) shows sky
// there. T = exp(-optical depth) of the medium between the camera and the
// source (out to max_range_m for a source at infinity).
struct GlareSource {
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  bool at_infinity = false;
  double intensity = 4.0;    // linear light at the source's image point
  double radius_px = 20.0;   // px, > 0
  double ghost_gain = 0.15;  // ghost's peak relative to the source's
};
void ApplyGlare(const std::vector<GlareSource>& sources, const Pose& X_WC, const PinholeIntrinsics& k,
                const std::vector<float>& depth_m, const MediumState& medium, double wavelength_nm,
                double max_range_m, LinearImage& image);

// Radial-tangential (Brown-Conrady, OpenCV's order k1 k2 p1 p2 k3) lens
// distortion of normalised coordinates (x, y) = (X/Z, Y/Z):
//   r² = x² + y², radial = 1 + k1 r² + k2 r⁴ + k3 r⁶,
//   x_d = x radial + 2 p1 x y + p2 (r² + 2 x²), y_d = y radial + p1 (r² + 2 y²) + 2 p2 x y,
//   u = fx x_d + cx - 0.5, v = fy y_d + cy - 0.5 (pixel centres, camera_renderer.h).
struct DistortionCoefficients {
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0, k3 = 0.0;
  bool none() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0; }
};

// Distorts pinhole renders into the image a lens with these coefficients
// gives. The render must come from render_intrinsics(): the same focal length
// on a canvas large enough that every output pixel's undistorted ray falls
// inside it. Apply samples bilinearly (light) or nearest (depth).
class Distortion {
 public:
  // Throws InputError when the model folds over inside the image (the
  // distorted radius stops growing with the undistorted one).
  Distortion(const PinholeIntrinsics& output, const DistortionCoefficients& d);
  const PinholeIntrinsics& render_intrinsics() const { return render_; }
  const PinholeIntrinsics& output_intrinsics() const { return output_; }
  // Where p_C (z > 0) lands in the distorted output image, px (centres at .0).
  Eigen::Vector2d Project(const Eigen::Vector3d& p_C) const;
  void Apply(const LinearImage& render, LinearImage& out) const;
  void ApplyDepth(const std::vector<float>& render_depth, std::vector<float>& out) const;

 private:
  PinholeIntrinsics output_;
  PinholeIntrinsics render_;
  DistortionCoefficients d_;
  std::vector<float> map_u_, map_v_;  // per output pixel, render pixel coordinates
};

// Something on or at the lens: an occluder (a finger, tape, a cover) or a
// smear. Shapes are in image fractions (0..1 across width and height).
// Transmission is 1 - opacity inside, blended to 1 over `softness` (a
// fraction of the image height) because the occluder is out of focus.
struct LensMask {
  enum class Shape { kRect, kCircle };
  Shape shape = Shape::kRect;
  double u0 = 0.0, v0 = 0.0, u1 = 1.0, v1 = 1.0;  // rect corners, fractions
  double cu = 0.5, cv = 0.5, radius = 0.2;         // circle, fractions of height for radius
  double opacity = 1.0;                            // [0, 1]
  double softness = 0.02;                          // fraction of height, ≥ 0
};
// Window dirt: `count` soft blobs placed by the random stream (seeded), each
// of `opacity`, radius between radius_min and radius_max (fractions of
// height). Same seed, same dirt.
struct LensDirt {
  int count = 0;
  double opacity = 0.5;
  double radius_min = 0.02, radius_max = 0.08;
};
// The per-pixel transmission of the masks and dirt for an image size
// (overlapping masks and blobs multiply). Blob j of the dirt draws
// random.Uniform(3j), (3j + 1), (3j + 2): centre u, centre v, radius. Throws
// InputError naming the mask or dirt field that is out of range.
std::vector<float> LensTransmission(int width, int height, const std::vector<LensMask>& masks,
                                    const LensDirt& dirt, const CounterRandom& random);
void ApplyTransmission(const std::vector<float>& transmission, LinearImage& image);

// Exposure of one frame.
struct ExposureSetting {
  double exposure_s = 0.005;  // s
  double gain = 1.0;          // ≥ 1, analogue gain
};

// The sensor: signal x = light × exposure_s / reference_exposure_s × gain in
// full-scale units; Poisson-Gaussian noise var = read² + gain·x/full_well_e
// (shot noise of the photo-electrons, amplified by the gain, plus read noise
// after it); clip to [0, 1] (saturation); encode y = x^(1/gamma); quantise to
// round(255 y). Grey output averages linear RGB with Rec. 601 luma weights
// before the noise, as a mono sensor would.
struct SensorModel {
  double reference_exposure_s = 0.005;  // s, exposure at which light 1.0 fills the sensor at gain 1
  double full_well_e = 10000.0;         // electrons at full scale and gain 1
  double read_noise = 0.002;            // σ in full-scale units
  double gamma = 2.2;
};
// `frame_key` keys the noise: output values 2j and 2j + 1 (row-major,
// channels interleaved) take the two deviates of CounterRandom::NormalPair(
// frame_key * pixels * out_channels + j), one hash per two values, so frames
// are reproducible and independent (each frame has its own counter block).
// out is width*height*out_channels bytes (out_channels 1 or 3). Throws
// InputError for out_channels other than 1 or 3 or a non-positive gamma,
// full_well_e or reference_exposure_s.
void Expose(const LinearImage& light, const ExposureSetting& exposure, const SensorModel& sensor,
            const CounterRandom& random, std::uint64_t frame_key, int out_channels, std::vector<std::uint8_t>& out);

// Mean linear signal of the exposed frame, before noise: what auto-exposure
// meters (mean over pixels of the grey value, clipped at 1).
double MeteredSignal(const LinearImage& light, const ExposureSetting& exposure, const SensorModel& sensor);

// Auto-exposure with limits: each frame moves exposure × gain toward the
// value that puts the metered signal at `target`, by a damped step in log
// space (a one-frame lag, as real controllers have); exposure time first up
// to max_exposure_s, then gain up to max_gain; down in the reverse order.
struct AutoExposureLimits {
  double target = 0.18;          // metered mean signal aimed at (full-scale units)
  double min_exposure_s = 20e-6;
  double max_exposure_s = 0.02;
  double max_gain = 16.0;
  double damping = 0.5;          // fraction of the log error corrected per frame, (0, 1]
};
class AutoExposure {
 public:
  // Throws InputError naming the limit that is out of range; `start` is
  // clamped into the limits.
  explicit AutoExposure(const AutoExposureLimits& limits, const ExposureSetting& start = {});
  const ExposureSetting& current() const { return current_; }
  // Meters `signal` taken with current() and returns the next frame's setting.
  const ExposureSetting& Update(double signal);

 private:
  AutoExposureLimits limits_;
  ExposureSetting current_;
};

}  // namespace gauntlet::sensors
