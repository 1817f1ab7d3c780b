#include "gauntlet/sensors/camera.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gauntlet/core/error.h"
#include "gauntlet/sensors/camera_renderer.h"

namespace gauntlet::sensors {
namespace {

// The motion sample pair around t and the fraction between them.
struct Bracket {
  std::size_t k = 0;
  double u = 0.0;
};

Bracket Find(const std::vector<CameraMotionSample>& motion, Timestamp t) {
  if (motion.empty() || t < motion.front().t || t > motion.back().t) {
    throw RunError("camera: no physics samples around t = " + std::to_string(t) + " ns (have " +
                   (motion.empty() ? std::string("none")
                                   : std::to_string(motion.front().t) + " to " + std::to_string(motion.back().t)) +
                   ")");
  }
  const auto it = std::upper_bound(motion.begin(), motion.end(), t,
                                   [](Timestamp value, const CameraMotionSample& s) { return value < s.t; });
  const std::size_t k = it == motion.end() ? motion.size() - 1 : static_cast<std::size_t>(it - motion.begin()) - 1;
  if (k + 1 >= motion.size()) return {k, 0.0};
  const double span = static_cast<double>(motion[k + 1].t - motion[k].t);
  return {k, span > 0.0 ? static_cast<double>(t - motion[k].t) / span : 0.0};
}

Pose BodyAt(const std::vector<CameraMotionSample>& motion, const Bracket& b) {
  if (b.u == 0.0) return motion[b.k].X_WB;
  return Interpolate(motion[b.k].X_WB, motion[b.k + 1].X_WB, b.u);
}

void MovingAt(const std::vector<CameraMotionSample>& motion, const Bracket& b, std::vector<Pose>& out) {
  const auto& a = motion[b.k].X_W_moving;
  out.resize(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    out[i] = b.u == 0.0 ? a[i] : Interpolate(a[i], motion[b.k + 1].X_W_moving[i], b.u);
  }
}

// Motion blur is integrated from sub-frames at most this many pixels of
// image motion apart: finer than the 3 x 3 blocks a corner detector looks
// at, and half the renders of one per pixel.
constexpr double kPixelsPerSubframe = 2.0;

// Points of a frame's depth map on a sparse grid, in its camera frame: the
// scene the next frame's blur is predicted from.
void SamplePoints(const std::vector<float>& depth_m, const PinholeIntrinsics& k, std::vector<Eigen::Vector3d>& out) {
  out.clear();
  for (int r = 8; r < k.height; r += 16) {
    for (int c = 8; c < k.width; c += 16) {
      const float z = depth_m[static_cast<std::size_t>(r) * static_cast<std::size_t>(k.width) + static_cast<std::size_t>(c)];
      if (!std::isfinite(z)) continue;
      out.emplace_back(z * (c + 0.5 - k.cx()) / k.fx(), z * (r + 0.5 - k.cy()) / k.fy(), z);
    }
  }
}

// The largest image motion, px, of the sampled scene points between camera
// poses a and b (each point fixed in the world, seen from a then from b);
// a point that leaves the space in front of the camera counts as the
// rotation alone would move it.
double LargestShiftPx(const std::vector<Eigen::Vector3d>& points_a, const Pose& a, const Pose& b, double f) {
  const Pose T_ba = b.inverse() * a;
  const double angle = Eigen::AngleAxisd(T_ba.linear()).angle();
  double largest = f * angle;
  for (const Eigen::Vector3d& p : points_a) {
    const Eigen::Vector3d q = T_ba * p;
    if (q.z() < 0.05) continue;
    const double du = q.x() / q.z() - p.x() / p.z(), dv = q.y() / q.z() - p.y() / p.z();
    largest = std::max(largest, f * std::hypot(du, dv));
  }
  return largest;
}

}  // namespace

struct Camera::Impl {
  CameraConfig config;
  Pose X_BC = Pose::Identity();
  Pose X_C0C1 = Pose::Identity();  // right camera in the left's frame
  std::optional<Distortion> distortion;
  PinholeIntrinsics render_intrinsics;
  std::unique_ptr<CameraRenderer> renderer;
  std::unique_ptr<PixelRays> rays;
  AutoExposure auto_exposure;
  CounterRandom drop_random;
  CounterRandom freeze_random;
  CounterRandom dirt_random;
  CounterRandom noise_random[2];
  std::vector<Eigen::Vector3d> scene_points;  // the last frame's, in its camera frame
  std::vector<std::shared_ptr<const std::vector<std::uint8_t>>> last_pixels;  // for frozen frames
  // Buffers reused across frames.
  RenderedImage render;
  LinearImage light, sub, distorted;
  std::vector<float> depth;
  std::vector<Pose> moving;

  Impl(const CameraConfig& c, std::uint64_t s)
      : config(c),
        auto_exposure(c.auto_exposure_limits, c.fixed_exposure),
        drop_random(s, c.name, "frame_drop"),
        freeze_random(s, c.name, "frame_freeze"),
        dirt_random(s, c.name, "lens_dirt"),
        noise_random{CounterRandom(s, c.name, "pixel_noise"), CounterRandom(s, c.right_name, "pixel_noise")} {}

  // Renders camera `eye` (0 left, 1 right) over the exposure into `light`,
  // and its depth into `depth`, in the render's geometry.
  void Integrate(int eye, Timestamp t_mid, double exposure_s, int subframes, float light_level,
                const std::vector<CameraMotionSample>& motion) {
    const PinholeIntrinsics& k = render_intrinsics;
    const int bands = config.rolling_shutter_s > 0.0 ? config.rolling_shutter_bands : 1;
    const auto row_values = static_cast<std::size_t>(3 * k.width);
    light.Resize(k.width, k.height, 3);
    std::fill(light.v.begin(), light.v.end(), 0.0f);
    depth.assign(static_cast<std::size_t>(k.width) * static_cast<std::size_t>(k.height), 0.0f);
    const float weight = 1.0f / static_cast<float>(subframes);
    for (int b = 0; b < bands; ++b) {
      const int row0 = b * k.height / bands, row1 = (b + 1) * k.height / bands;
      // Rows of a rolling shutter are exposed centred on t_mid, top first.
      const double band_offset_s = bands == 1 ? 0.0 : config.rolling_shutter_s * ((b + 0.5) / bands - 0.5);
      for (int j = 0; j < subframes; ++j) {
        const double offset_s = band_offset_s + exposure_s * ((j + 0.5) / subframes - 0.5);
        const Bracket at = Find(motion, t_mid + static_cast<Timestamp>(std::llround(offset_s * 1e9)));
        MovingAt(motion, at, moving);
        Pose X_WC = BodyAt(motion, at) * X_BC;
        if (eye == 1) X_WC = X_WC * X_C0C1;
        const bool depth_frame = j == subframes / 2;  // the sub-frame nearest the band's mid-exposure
        renderer->Render(X_WC, moving, render, depth_frame);
        LinearFromRender(render, light_level, sub);
        for (int r = row0; r < row1; ++r) {
          const std::size_t begin = static_cast<std::size_t>(r) * row_values;
          for (std::size_t i = begin; i < begin + row_values; ++i) light.v[i] += weight * sub.v[i];
        }
        if (depth_frame) {
          const auto w = static_cast<std::size_t>(k.width);
          std::copy(render.depth_m.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(row0) * w),
                    render.depth_m.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(row1) * w),
                    depth.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(row0) * w));
        }
      }
    }
  }
};

Camera::Camera(const CameraConfig& config, const std::string& mjcf, const std::string& body, const Pose& X_BS,
               std::uint64_t seed) {
  config.Validate();
  impl_ = std::make_unique<Impl>(config, seed);
  Impl& s = *impl_;
  s.X_BC = X_BS * CameraInSite();
  s.X_C0C1 = MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(config.baseline_m, 0.0, 0.0));
  s.render_intrinsics = config.intrinsics;
  if (!config.distortion.none()) {
    s.distortion.emplace(config.intrinsics, config.distortion);
    s.render_intrinsics = s.distortion->render_intrinsics();
  }
  s.renderer = std::make_unique<CameraRenderer>(mjcf, s.render_intrinsics, body);
  s.rays = std::make_unique<PixelRays>(s.render_intrinsics);
  s.last_pixels.resize(config.stereo ? 2 : 1);
}

Camera::~Camera() = default;

const CameraConfig& Camera::config() const { return impl_->config; }
Timestamp Camera::period() const { return PeriodFromRate(impl_->config.rate_hz); }
Timestamp Camera::half_span() const {
  return static_cast<Timestamp>(std::ceil(impl_->config.LatencyS() * 1e9));
}
const std::vector<std::string>& Camera::moving_bodies() const { return impl_->renderer->moving_bodies(); }
const Pose& Camera::X_BC() const { return impl_->X_BC; }
const PinholeIntrinsics& Camera::intrinsics() const { return impl_->config.intrinsics; }

CameraCapture Camera::Capture(std::int64_t index, Timestamp t_mid, const std::vector<CameraMotionSample>& motion,
                              const Medium& medium, const CameraConditions& conditions) {
  Impl& s = *impl_;
  const CameraConfig& c = s.config;
  const PinholeIntrinsics& out_k = c.intrinsics;
  const int eyes = c.stereo ? 2 : 1;
  for (const auto& m : motion) {
    if (m.X_W_moving.size() != moving_bodies().size()) {
      throw RunError("camera " + c.name + ": a motion sample has " + std::to_string(m.X_W_moving.size()) +
                     " moving-body poses, expected " + std::to_string(moving_bodies().size()));
    }
  }
  CameraCapture capture;
  capture.width = out_k.width;
  capture.height = out_k.height;
  capture.X_WC_left = BodyAt(motion, Find(motion, t_mid)) * s.X_BC;

  // Lost frames: the driver delivers nothing and auto-exposure does not see them.
  const double p_drop = 1.0 - (1.0 - c.frame_drop_probability) * (1.0 - conditions.drop_probability);
  if (p_drop > 0.0 && s.drop_random.Uniform(static_cast<std::uint64_t>(index)) < p_drop) {
    capture.dropped = true;
    return capture;
  }
  const auto make_frame = [&](int eye, std::shared_ptr<const std::vector<std::uint8_t>> pixels) {
    CameraFrame f;
    f.t = t_mid;
    f.sensor = eye == 0 ? c.name : c.right_name;
    f.camera_index = eye;
    f.width = out_k.width;
    f.height = out_k.height;
    f.channels = c.channels;
    f.pixels = std::move(pixels);
    return f;
  };
  if (conditions.freeze_probability > 0.0 && s.last_pixels[0] != nullptr &&
      s.freeze_random.Uniform(static_cast<std::uint64_t>(index)) < conditions.freeze_probability) {
    capture.frozen = true;
    for (int eye = 0; eye < eyes; ++eye) capture.frames.push_back(make_frame(eye, s.last_pixels[static_cast<std::size_t>(eye)]));
    return capture;
  }

  const ExposureSetting exposure = conditions.exposure ? *conditions.exposure
                                   : c.auto_exposure  ? s.auto_exposure.current()
                                                      : c.fixed_exposure;
  capture.exposure = exposure;
  // Sub-frames: one per kPixelsPerSubframe of the largest image motion
  // during the exposure, predicted from the last frame's scene points and
  // the camera's motion from the exposure's start to its end (rows of a
  // rolling shutter each move as much). The first frame, with no scene yet,
  // takes the most.
  int subframes = 1;
  if (c.max_subframes > 1) {
    const auto half = static_cast<Timestamp>(std::llround(0.5 * exposure.exposure_s * 1e9));
    const Pose a = BodyAt(motion, Find(motion, t_mid - half)) * s.X_BC;
    const Pose b = BodyAt(motion, Find(motion, t_mid + half)) * s.X_BC;
    const double shift_px = s.scene_points.empty() ? std::numeric_limits<double>::infinity()
                                                   : LargestShiftPx(s.scene_points, a, b, out_k.fy());
    subframes = shift_px >= c.max_subframes * kPixelsPerSubframe
                    ? c.max_subframes
                    : std::max(1, static_cast<int>(std::ceil(shift_px / kPixelsPerSubframe)));
  }
  capture.subframes = subframes;

  // The scene's light level scales the linear light of the render taken at
  // the world's nominal lights: dimming the GL lights instead would leave a
  // dark scene a few of the render's 256 levels, which the gain then
  // amplifies into steps no real sensor shows.
  const MediumState medium_now = medium.At(t_mid);
  const PinholeIntrinsics& rk = s.render_intrinsics;
  const Eigen::Vector3f airlight = Eigen::Vector3f::Constant(static_cast<float>(c.airlight * conditions.light_level));
  std::vector<float> transmission;
  if (!conditions.masks.empty() || conditions.dirt.count > 0) {
    transmission = LensTransmission(out_k.width, out_k.height, conditions.masks, conditions.dirt, s.dirt_random);
  }
  for (int eye = 0; eye < eyes; ++eye) {
    s.Integrate(eye, t_mid, exposure.exposure_s, subframes, static_cast<float>(conditions.light_level), motion);
    const Pose X_WC = eye == 0 ? capture.X_WC_left : capture.X_WC_left * s.X_C0C1;
    if (eye == 0) SamplePoints(s.depth, rk, s.scene_points);
    if (!conditions.dark_regions.empty()) ApplyDarkness(conditions.dark_regions, X_WC, *s.rays, s.depth, s.light);
    if (!medium_now.empty()) {
      ApplyHaze(medium_now, X_WC, *s.rays, s.depth, airlight, kVisibleWavelengthNm, rk.zfar_m, s.light);
    }
    if (!conditions.glare.empty()) {
      ApplyGlare(conditions.glare, X_WC, rk, s.depth, medium_now, kVisibleWavelengthNm, rk.zfar_m, s.light);
    }
    if (conditions.blackout) std::fill(s.light.v.begin(), s.light.v.end(), 0.0f);
    LinearImage* image = &s.light;
    if (s.distortion) {
      s.distortion->Apply(s.light, s.distorted);
      image = &s.distorted;
    }
    if (!transmission.empty()) ApplyTransmission(transmission, *image);
    auto pixels = std::make_shared<std::vector<std::uint8_t>>();
    const std::uint64_t frame_key = static_cast<std::uint64_t>(index);
    Expose(*image, exposure, c.sensor, s.noise_random[eye], frame_key, c.channels, *pixels);
    if (eye == 0) {
      if (c.auto_exposure && !conditions.exposure) s.auto_exposure.Update(MeteredSignal(*image, exposure, c.sensor));
      if (s.distortion) {
        s.distortion->ApplyDepth(s.depth, capture.depth_m);
      } else {
        capture.depth_m = s.depth;
      }
    }
    s.last_pixels[static_cast<std::size_t>(eye)] = pixels;
    capture.frames.push_back(make_frame(eye, std::move(pixels)));
  }
  return capture;
}

}  // namespace gauntlet::sensors
