// Tests for sensors/camera/src/camera_image.cpp.
//
// Expectations are closed forms written out here, independent of the code
// under test: the IEC 61966-2-1 sRGB curve, pinhole ray geometry (a ray's
// length per unit of z depth is 1 / cos θ), Beer-Lambert transmittance of a
// homogeneous medium, the Brown-Conrady formula, the variance of a
// Poisson-Gaussian signal after 8-bit quantisation, a Lorentzian glare
// profile and a damped log-space controller. Images hold float values, so
// most tolerances are a few float ulps of the values involved; statistical
// ones are derived next to their tests.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gauntlet/core/error.h"
#include "gauntlet/core/frames.h"
#include "gauntlet/core/rng.h"
#include "gauntlet/core/time.h"
#include "gauntlet/sensors/camera_image.h"
#include "gauntlet/sensors/medium.h"

namespace gauntlet::sensors {
namespace {

using ::testing::HasSubstr;

constexpr double kInf = std::numeric_limits<double>::infinity();
// Relative rounding of float values computed in a few operations.
constexpr double kFloatRel = 1e-6;

PinholeIntrinsics Vga() {
  PinholeIntrinsics k;
  k.width = 640;
  k.height = 480;
  k.fovy_deg = 60.0;
  return k;
}

// f = (height / 2) / tan(fovy / 2), the pinhole focal length in px.
double FocalPx(const PinholeIntrinsics& k) {
  return 0.5 * k.height / std::tan(0.5 * k.fovy_deg * std::numbers::pi / 180.0);
}

LinearImage Flat(int width, int height, int channels, float value) {
  LinearImage image;
  image.Resize(width, height, channels);
  std::fill(image.v.begin(), image.v.end(), value);
  return image;
}

// Camera looking along world +x from (1, 2, 3): C's x right = -y_W, y down = -z_W.
Pose CameraAlongX() {
  Eigen::Matrix3d R_WC;
  R_WC.col(0) = -Eigen::Vector3d::UnitY();
  R_WC.col(1) = -Eigen::Vector3d::UnitZ();
  R_WC.col(2) = Eigen::Vector3d::UnitX();
  return MakePose(R_WC, Eigen::Vector3d(1.0, 2.0, 3.0));
}

MediumVolume Volume(MediumKind kind, VolumeShape shape, double alpha) {
  MediumVolume v;
  v.name = "haze";
  v.kind = kind;
  v.shape = shape;
  v.alpha_550_per_m = alpha;
  v.from = 0;
  v.to = FromSeconds(100.0);
  return v;
}

// ------------------------------------------------------------- sRGB, rays

TEST(LinearFromRender, DecodesTheSrgbCurve) {
  RenderedImage render;
  render.width = 5;
  render.height = 1;
  render.rgb = {0, 10, 128, 200, 255, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0};
  LinearImage out;
  LinearFromRender(render, 1.0f, out);
  ASSERT_EQ(out.width, 5);
  ASSERT_EQ(out.channels, 3);
  // IEC 61966-2-1: c / 12.92 for c ≤ 0.04045 (byte 10 is below 10.31),
  // ((c + 0.055) / 1.055)^2.4 above. 0.2158605 is quoted to 7 digits, so
  // 2e-7 covers its rounding and the float table's.
  EXPECT_EQ(out.at(0, 0, 0), 0.0f);
  EXPECT_NEAR(out.at(0, 0, 1), 10.0 / 255.0 / 12.92, 1e-9);
  EXPECT_NEAR(out.at(0, 0, 2), 0.2158605, 2e-7);
  EXPECT_NEAR(out.at(0, 1, 0), std::pow((200.0 / 255.0 + 0.055) / 1.055, 2.4), 1e-7);
  EXPECT_EQ(out.at(0, 1, 1), 1.0f);

  LinearImage scaled;
  LinearFromRender(render, 2.5f, scaled);
  EXPECT_NEAR(scaled.at(0, 0, 2), 2.5 * 0.2158605, 5e-7);
}

TEST(PixelRays, CornerAndCentreGeometry) {
  const PinholeIntrinsics k = Vga();
  const PixelRays rays(k);
  ASSERT_EQ(rays.width(), 640);
  ASSERT_EQ(rays.height(), 480);
  const double f = FocalPx(k);
  // Pixel (u, v) centre is (u + 0.5 - w/2, v + 0.5 - h/2) px off the axis;
  // 1 / cos θ = sqrt(f² + du² + dv²) / f.
  const auto expect_ray = [&](int row, int col) {
    const double du = col + 0.5 - 320.0, dv = row + 0.5 - 240.0;
    const double slant = std::sqrt(f * f + du * du + dv * dv);
    EXPECT_NEAR(rays.length_per_depth(row, col), slant / f, kFloatRel) << row << ", " << col;
    const Eigen::Vector3f& d = rays.dir_C(row, col);
    EXPECT_NEAR(d.norm(), 1.0, kFloatRel);
    EXPECT_NEAR(d.x(), du / slant, kFloatRel);
    EXPECT_NEAR(d.y(), dv / slant, kFloatRel);
    EXPECT_NEAR(d.z(), f / slant, kFloatRel);
  };
  expect_ray(0, 0);
  expect_ray(479, 639);
  expect_ray(0, 639);
  expect_ray(240, 320);
  // The corner's closed form: f = 240 / tan 30° = 415.6922 px.
  EXPECT_NEAR(rays.length_per_depth(0, 0),
              std::sqrt(1.0 + (319.5 * 319.5 + 239.5 * 239.5) / (415.69219381653056 * 415.69219381653056)),
              kFloatRel);
  EXPECT_GT(rays.length_per_depth(0, 0), 1.38);  // corners: the ray is 39 % longer than z
}

// ------------------------------------------------------------- haze

TEST(ApplyHaze, HomogeneousFogFollowsRayLength) {
  const PinholeIntrinsics k = Vga();
  const PixelRays rays(k);
  const double alpha = 0.1;  // 1/m at 550 nm
  const MediumState medium =
      Medium({Volume(MediumKind::kFog, VolumeShape::kEverywhere, alpha)}).At(FromSeconds(1.0));
  const Pose X_WC = CameraAlongX();
  const double z = 20.0, max_range = 150.0;
  std::vector<float> depth(640 * 480, static_cast<float>(z));
  depth[static_cast<std::size_t>(100 * 640 + 50)] = std::numeric_limits<float>::infinity();  // sky

  LinearImage image = Flat(640, 480, 3, 0.0f);
  const float J[3] = {0.8f, 0.5f, 0.2f};
  for (std::size_t i = 0; i < image.v.size(); ++i) image.v[i] = J[i % 3];
  const Eigen::Vector3f A(0.6f, 0.7f, 0.9f);
  std::vector<float> t;
  ApplyHaze(medium, X_WC, rays, depth, A, kVisibleWavelengthNm, max_range, image, &t);
  ASSERT_EQ(t.size(), depth.size());

  const double f = FocalPx(k);
  // t = exp(-α r), r = z / cos θ; the relative error of r (float ray
  // factors, 1e-7) times α r ≤ 2.8 stays below 1e-6 in t.
  const auto expect_pixel = [&](int row, int col, double r) {
    const double t_expected = std::exp(-alpha * r);
    EXPECT_NEAR(t[static_cast<std::size_t>(row * 640 + col)], t_expected, kFloatRel) << row << ", " << col;
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(image.at(row, col, c), J[c] * t_expected + A[c] * (1.0 - t_expected), kFloatRel);
    }
  };
  for (const auto& [row, col] : std::vector<std::pair<int, int>>{{0, 0}, {0, 639}, {479, 0}, {479, 639}, {240, 320}}) {
    const double du = col + 0.5 - 320.0, dv = row + 0.5 - 240.0;
    const double cos_theta = f / std::sqrt(f * f + du * du + dv * dv);
    expect_pixel(row, col, z / cos_theta);
  }
  // The corner's ray is 39 % longer than its depth: t differs visibly from exp(-α z).
  EXPECT_LT(t[0], std::exp(-alpha * z) - 0.02);
  expect_pixel(100, 50, max_range);
}

TEST(ApplyHaze, CameraAndLidarSeeTheSameDust) {
  const PinholeIntrinsics k = Vga();
  const PixelRays rays(k);
  // A dust box in front of the camera, with a soft edge, covering part of
  // the view; dust's α does not depend on wavelength.
  MediumVolume dust = Volume(MediumKind::kDust, VolumeShape::kBox, 0.4);
  dust.center_W = Eigen::Vector3d(6.0, 3.0, 3.5);
  dust.half_extents_m = Eigen::Vector3d(2.0, 2.0, 1.5);
  dust.falloff_m = 0.8;
  const MediumState medium = Medium({dust}).At(FromSeconds(1.0));
  const Pose X_WC = CameraAlongX();
  std::vector<float> depth(640 * 480, 9.0f);
  for (int col = 0; col < 640; col += 7) depth[static_cast<std::size_t>(30 * 640 + col)] = std::numeric_limits<float>::infinity();
  LinearImage image = Flat(640, 480, 1, 0.5f);
  std::vector<float> t;
  ApplyHaze(medium, X_WC, rays, depth, Eigen::Vector3f(0.7f, 0.7f, 0.7f), kVisibleWavelengthNm, 60.0, image, &t);

  const double f = FocalPx(k);
  int in_dust = 0;
  for (int row = 0; row < 480; row += 15) {
    for (int col = 0; col < 640; col += 7) {
      const std::size_t i = static_cast<std::size_t>(row * 640 + col);
      // The pixel's world ray built independently: (du, dv, f) rotated to W.
      const Eigen::Vector3d ray_C(col + 0.5 - 320.0, row + 0.5 - 240.0, f);
      const Eigen::Vector3d dir_W = X_WC.linear() * ray_C.normalized();
      const double length = std::isfinite(depth[i]) ? depth[i] * ray_C.norm() / f : 60.0;
      const double lidar = medium.OpticalDepth(X_WC.translation(), dir_W, length, kLidarWavelengthNm);
      // -ln t of a float t: 1e-7 absolute, plus the float ray direction
      // (1e-7 relative) moving the chord through the 0.8 m ramp: < 1e-5.
      EXPECT_NEAR(-std::log(t[i]), lidar, 1e-5) << row << ", " << col;
      if (lidar > 0.1) ++in_dust;
    }
  }
  EXPECT_GT(in_dust, 100);  // the comparison covered dusty pixels
}

TEST(ApplyHaze, EmptyMediumChangesNothing) {
  const PixelRays rays(Vga());
  LinearImage image = Flat(640, 480, 3, 0.3f);
  std::vector<float> depth(640 * 480, 5.0f);
  std::vector<float> t;
  ApplyHaze(MediumState(), Pose::Identity(), rays, depth, Eigen::Vector3f::Ones(), kVisibleWavelengthNm, 100.0,
            image, &t);
  EXPECT_TRUE(std::all_of(image.v.begin(), image.v.end(), [](float x) { return x == 0.3f; }));
  ASSERT_EQ(t.size(), depth.size());
  EXPECT_TRUE(std::all_of(t.begin(), t.end(), [](float x) { return x == 1.0f; }));
}

// ------------------------------------------------------------- sensor

SensorModel NoiseFree(double gamma) {
  SensorModel s;
  s.read_noise = 0.0;
  s.full_well_e = 1e30;  // no shot noise
  s.gamma = gamma;
  return s;
}

TEST(Expose, NoiseFreeEncodingIsRoundedGamma) {
  // A ramp of signals against round(255 x^(1/2.2)) computed in double.
  LinearImage light;
  light.Resize(1000, 1, 1);
  for (int i = 0; i < 1000; ++i) light.v[static_cast<std::size_t>(i)] = static_cast<float>((i + 0.37) / 1000.0);
  const CounterRandom random(1, "camera", "noise");
  std::vector<std::uint8_t> out;
  Expose(light, ExposureSetting{0.005, 1.0}, NoiseFree(2.2), random, 0, 1, out);
  ASSERT_EQ(out.size(), 1000u);
  for (int i = 0; i < 1000; ++i) {
    const double x = light.v[static_cast<std::size_t>(i)];
    EXPECT_EQ(out[static_cast<std::size_t>(i)], std::lround(255.0 * std::pow(x, 1.0 / 2.2))) << x;
  }
  // Grey from RGB with Rec. 601 weights: 0.299·0.1 + 0.587·0.5 + 0.114·0.9
  // = 0.4255 → round(108.5025) = 109 at gamma 1.
  LinearImage rgb = Flat(4, 3, 3, 0.0f);
  for (std::size_t i = 0; i < rgb.v.size(); i += 3) {
    rgb.v[i] = 0.1f;
    rgb.v[i + 1] = 0.5f;
    rgb.v[i + 2] = 0.9f;
  }
  Expose(rgb, ExposureSetting{0.005, 1.0}, NoiseFree(1.0), random, 0, 1, out);
  ASSERT_EQ(out.size(), 12u);
  EXPECT_TRUE(std::all_of(out.begin(), out.end(), [](std::uint8_t b) { return b == 109; }));
  // Exposure and gain scale the signal: 0.1 × (0.0025 / 0.005) × 4 = 0.2 → 51.
  Expose(Flat(4, 3, 1, 0.1f), ExposureSetting{0.0025, 4.0}, NoiseFree(1.0), random, 0, 3, out);
  ASSERT_EQ(out.size(), 36u);
  EXPECT_TRUE(std::all_of(out.begin(), out.end(), [](std::uint8_t b) { return b == 51; }));
}

struct NoiseCase {
  float light;
  ExposureSetting exposure;
};

TEST(Expose, NoiseVarianceMatchesPoissonGaussian) {
  const SensorModel sensor = [] {
    SensorModel s;
    s.gamma = 1.0;  // the bytes are the linear signal
    return s;
  }();
  const CounterRandom random(7, "camera", "noise");
  const std::size_t n = 640 * 480;
  std::vector<std::uint8_t> out;
  for (const NoiseCase& c : {NoiseCase{0.05f, {0.005, 1.0}}, NoiseCase{0.2f, {0.005, 1.0}},
                             NoiseCase{0.6f, {0.005, 1.0}}, NoiseCase{0.2f, {0.0025, 2.0}}}) {
    const LinearImage light = Flat(640, 480, 1, c.light);
    Expose(light, c.exposure, sensor, random, 3, 1, out);
    ASSERT_EQ(out.size(), n);
    double sum = 0.0, sum2 = 0.0;
    for (std::uint8_t b : out) {
      const double y = b / 255.0;
      sum += y;
      sum2 += y * y;
    }
    const double mean = sum / static_cast<double>(n);
    const double var = (sum2 - static_cast<double>(n) * mean * mean) / static_cast<double>(n - 1);
    const double x = c.light * c.exposure.exposure_s / sensor.reference_exposure_s * c.exposure.gain;
    // var = read² + gain x / full_well, plus the uniform quantisation error
    // of one step h = 1/255: h² / 12 (Sheppard; exact to exp(-2π² σ²/h²)
    // ≈ 1e-5 relative for σ ≥ 0.003 = 0.77 h, the smallest case here).
    const double var_signal = sensor.read_noise * sensor.read_noise + c.exposure.gain * x / sensor.full_well_e;
    const double var_expected = var_signal + 1.0 / (12.0 * 255.0 * 255.0);
    // The sample variance of N near-Gaussian values has relative standard
    // deviation sqrt(2 / (N - 1)) = 0.26 %; 5 of those bound it.
    EXPECT_NEAR(var / var_expected, 1.0, 5.0 * std::sqrt(2.0 / static_cast<double>(n - 1))) << c.light;
    // The mean is x (noise and rounding are unbiased) within 5 standard errors.
    EXPECT_NEAR(mean, x, 5.0 * std::sqrt(var_expected / static_cast<double>(n))) << c.light;
  }
}

// The noise follows its stated counter layout: output values 2j and 2j + 1
// take the two deviates of NormalPair(frame_key * n + j). An odd count over
// several draw batches (1,073 values), read noise only (σ = 0.05, 12.75
// counts; the shot noise of a 10^12 e- well is nil) and gamma 1, so each
// byte is round(255 (x + σ z)): within one count of it (float rounding at a
// step's edge), where a misplaced deviate would be off by several on
// nearly every value.
TEST(Expose, NoiseTakesTheStatedDeviates) {
  SensorModel sensor;
  sensor.gamma = 1.0;
  sensor.read_noise = 0.05;
  sensor.full_well_e = 1e12;
  const CounterRandom random(7, "camera", "noise");
  const LinearImage light = Flat(37, 29, 1, 0.5f);
  const std::size_t n = 37 * 29;
  const std::uint64_t frame_key = 2;
  std::vector<std::uint8_t> out;
  Expose(light, ExposureSetting{0.005, 1.0}, sensor, random, frame_key, 1, out);
  ASSERT_EQ(out.size(), n);
  int off = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const CounterRandom::Pair pair = random.NormalPair(frame_key * n + i / 2);
    const double z = i % 2 == 0 ? pair.first : pair.second;
    const double expected = std::clamp(std::round(255.0 * (0.5 + 0.05 * z)), 0.0, 255.0);
    off += std::abs(out[i] - expected) > 1.0;
  }
  EXPECT_EQ(off, 0);
}

TEST(Expose, FramesAreReproducibleAndIndependent) {
  const CounterRandom random(7, "camera", "noise");
  const LinearImage light = Flat(64, 48, 3, 0.3f);
  std::vector<std::uint8_t> a, b, c;
  Expose(light, {}, SensorModel{}, random, 5, 3, a);
  Expose(light, {}, SensorModel{}, random, 5, 3, b);
  Expose(light, {}, SensorModel{}, random, 6, 3, c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(Expose, SaturatesToFullScale) {
  // Light 2.0 is twice full scale; its noise σ = sqrt(0.002² + 2/10⁴) =
  // 0.014, so x - 1 = 70 σ: every pixel clips to 255.
  const CounterRandom random(7, "camera", "noise");
  std::vector<std::uint8_t> out;
  Expose(Flat(640, 480, 3, 2.0f), {}, SensorModel{}, random, 0, 3, out);
  ASSERT_EQ(out.size(), 640u * 480u * 3u);
  EXPECT_TRUE(std::all_of(out.begin(), out.end(), [](std::uint8_t b) { return b == 255; }));
}

TEST(Expose, RejectsBadChannelsWithMessage) {
  const CounterRandom random(7, "camera", "noise");
  std::vector<std::uint8_t> out;
  try {
    Expose(Flat(4, 4, 3, 0.1f), {}, SensorModel{}, random, 0, 2, out);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("channels = 2: must be 1 or 3"));
  }
}

TEST(MeteredSignal, MeanClippedGrey) {
  // Half the pixels at 0.2, half at 5 (clipped to 1): mean 0.6 at unit scale;
  // doubling the exposure doubles the unclipped half only: (0.4 + 1) / 2.
  LinearImage light = Flat(10, 10, 1, 0.2f);
  std::fill(light.v.begin() + 50, light.v.end(), 5.0f);
  EXPECT_NEAR(MeteredSignal(light, {0.005, 1.0}, SensorModel{}), 0.6, 1e-7);
  EXPECT_NEAR(MeteredSignal(light, {0.005, 2.0}, SensorModel{}), 0.7, 1e-7);
}

// ------------------------------------------------------------- distortion

DistortionCoefficients Typical() {
  DistortionCoefficients d;
  d.k1 = -0.28;
  d.k2 = 0.07;
  d.p1 = 1e-3;
  d.p2 = -5e-4;
  d.k3 = 0.0;
  return d;
}

// The header's Brown-Conrady formula, written out again.
Eigen::Vector2d DistortedPixel(const DistortionCoefficients& d, const PinholeIntrinsics& k, const Eigen::Vector3d& p) {
  const double x = p.x() / p.z(), y = p.y() / p.z();
  const double r2 = x * x + y * y;
  const double radial = 1.0 + d.k1 * r2 + d.k2 * r2 * r2 + d.k3 * r2 * r2 * r2;
  const double xd = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
  const double yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
  const double f = FocalPx(k);
  return {f * xd + k.width / 2.0 - 0.5, f * yd + k.height / 2.0 - 0.5};
}

// The point seen at render pixel (u, v) (centres at integers), at z = 1.
Eigen::Vector3d RenderRay(const PinholeIntrinsics& render, double u, double v) {
  const double f = FocalPx(render);
  return {(u + 0.5 - render.width / 2.0) / f, (v + 0.5 - render.height / 2.0) / f, 1.0};
}

TEST(Distortion, ProjectMatchesClosedForm) {
  const Distortion lens(Vga(), Typical());
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.0, 0.0, 1.0), Eigen::Vector3d(0.3, -0.2, 1.0),
                                   Eigen::Vector3d(-2.0, 1.5, 3.0), Eigen::Vector3d(0.7, 0.5, 1.0)}) {
    // Same formula in double: rounding only (px values ~ 1e3, 1e-9 px).
    EXPECT_TRUE(lens.Project(p).isApprox(DistortedPixel(Typical(), Vga(), p), 1e-12)) << p.transpose();
  }
}

// Checks the distortion map of `d` on a VGA image: round trip, canvas
// margins, nearest-sample depth.
void CheckMap(const DistortionCoefficients& d) {
  const PinholeIntrinsics out_k = Vga();
  const Distortion lens(out_k, d);
  const PinholeIntrinsics& rk = lens.render_intrinsics();
  EXPECT_EQ(lens.output_intrinsics().width, 640);
  EXPECT_EQ(rk.width % 2, 0);
  EXPECT_EQ(rk.height % 2, 0);
  // Barrel distortion (k1 < 0) needs a pinhole canvas wider than the image;
  // pincushion a narrower one.
  EXPECT_EQ(rk.width > 640, d.k1 < 0.0);
  EXPECT_EQ(rk.height > 480, d.k1 < 0.0);
  EXPECT_NEAR(FocalPx(rk), FocalPx(out_k), 1e-9);  // same focal length, rounding of fovy only

  // A render whose channels are its own pixel coordinates: bilinear
  // interpolation of a linear ramp is exact, so the output holds the map.
  LinearImage coords = Flat(rk.width, rk.height, 3, 0.0f);
  for (int row = 0; row < rk.height; ++row) {
    for (int col = 0; col < rk.width; ++col) {
      coords.at(row, col, 0) = static_cast<float>(col);
      coords.at(row, col, 1) = static_cast<float>(row);
    }
  }
  LinearImage mapped;
  lens.Apply(coords, mapped);
  ASSERT_EQ(mapped.width, 640);
  ASSERT_EQ(mapped.height, 480);
  double min_u = kInf, max_u = -kInf, min_v = kInf, max_v = -kInf, worst = 0.0;
  for (int row = 0; row < 480; ++row) {
    for (int col = 0; col < 640; ++col) {
      const double u = mapped.at(row, col, 0), v = mapped.at(row, col, 1);
      min_u = std::min(min_u, u);
      max_u = std::max(max_u, u);
      min_v = std::min(min_v, v);
      max_v = std::max(max_v, v);
      // The render pixel's ray re-distorts to this output pixel. Float
      // coordinates (ulp 6e-5 px at 800) bound the error well below 1e-3 px.
      const Eigen::Vector2d back = DistortedPixel(d, out_k, RenderRay(rk, u, v));
      worst = std::max(worst, (back - Eigen::Vector2d(col, row)).norm());
    }
  }
  EXPECT_LT(worst, 1e-3);
  // Every bilinear footprint (the sample and the next pixel) stays 2 px
  // inside the canvas, and the canvas is no larger than that needs: on the
  // tighter side of each axis (tangential terms make the two differ) the
  // margin is under 3 px, one px of rounding up to whole pixels.
  const double margin_u = std::min(min_u, rk.width - 1.0 - max_u);
  const double margin_v = std::min(min_v, rk.height - 1.0 - max_v);
  EXPECT_GE(margin_u, 2.0);
  EXPECT_LT(margin_u, 3.0);
  EXPECT_GE(margin_v, 2.0);
  EXPECT_LT(margin_v, 3.0);

  // Depth by nearest sample: a render depth encoding its pixel index lands
  // at the rounded map position.
  std::vector<float> depth(static_cast<std::size_t>(rk.width * rk.height));
  for (std::size_t i = 0; i < depth.size(); ++i) depth[i] = static_cast<float>(i);
  std::vector<float> depth_out;
  lens.ApplyDepth(depth, depth_out);
  ASSERT_EQ(depth_out.size(), 640u * 480u);
  for (int row = 0; row < 480; row += 37) {
    for (int col = 0; col < 640; col += 41) {
      const auto index = static_cast<long>(depth_out[static_cast<std::size_t>(row * 640 + col)]);
      const double du = static_cast<double>(index % rk.width) - mapped.at(row, col, 0);
      const double dv = static_cast<double>(index / rk.width) - mapped.at(row, col, 1);
      EXPECT_LE(std::abs(du), 0.5 + 1e-3);
      EXPECT_LE(std::abs(dv), 0.5 + 1e-3);
    }
  }
}

TEST(Distortion, MapRoundTripsAndCanvasCoversBarrel) { CheckMap(Typical()); }

TEST(Distortion, MapRoundTripsAndCanvasCoversPincushion) {
  DistortionCoefficients d;
  d.k1 = 0.15;
  d.k3 = 0.02;
  d.p1 = -1e-3;
  d.p2 = 2e-3;
  CheckMap(d);
}

TEST(Distortion, MarkerLandsWhereProjectSays) {
  const Distortion lens(Vga(), Typical());
  const PinholeIntrinsics& rk = lens.render_intrinsics();
  for (const auto& [mu, mv] : std::vector<std::pair<int, int>>{{rk.width * 4 / 5, rk.height / 4}, {rk.width / 2, rk.height / 2},
                                                             {rk.width / 6, rk.height * 5 / 6}}) {
    LinearImage render = Flat(rk.width, rk.height, 1, 0.0f);
    render.at(mv, mu, 0) = 1.0f;
    LinearImage out;
    lens.Apply(render, out);
    const auto peak = std::max_element(out.v.begin(), out.v.end());
    ASSERT_GT(*peak, 0.0f);
    const auto index = static_cast<int>(peak - out.v.begin());
    const Eigen::Vector2d predicted = lens.Project(RenderRay(rk, mu, mv));
    // The brightest output pixel is the one sampling nearest the marker:
    // within one output pixel of where the marker's ray projects.
    EXPECT_LE((Eigen::Vector2d(index % 640, index / 640) - predicted).norm(), 1.0) << predicted.transpose();
  }
}

TEST(Distortion, FoldOverThrowsNamingCoefficients) {
  // r_d = r (1 - 0.5 r²) peaks at r = 0.816 with r_d = 0.544, short of the
  // VGA corner's normalised radius 0.962: the model folds inside the image.
  DistortionCoefficients d;
  d.k1 = -0.5;
  try {
    const Distortion lens(Vga(), d);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("k1 = -0.5"));
    EXPECT_THAT(e.what(), HasSubstr("folds over"));
  }
}

TEST(Distortion, NoneIsIdentity) {
  const Distortion lens(Vga(), DistortionCoefficients{});
  EXPECT_EQ(lens.render_intrinsics().width, 640);
  EXPECT_EQ(lens.render_intrinsics().height, 480);
  EXPECT_EQ(lens.render_intrinsics().fovy_deg, 60.0);
  LinearImage render = Flat(640, 480, 3, 0.0f);
  for (std::size_t i = 0; i < render.v.size(); ++i) render.v[i] = static_cast<float>(i % 1013) * 0.001f;
  LinearImage out;
  lens.Apply(render, out);
  EXPECT_EQ(out.v, render.v);
  std::vector<float> depth(640 * 480, 3.0f), depth_out;
  depth[77] = 1.0f;
  lens.ApplyDepth(depth, depth_out);
  EXPECT_EQ(depth_out, depth);
  // Plain pinhole: f x + cx - 0.5.
  const Eigen::Vector2d uv = lens.Project(Eigen::Vector3d(0.1, -0.2, 2.0));
  EXPECT_NEAR(uv.x(), FocalPx(Vga()) * 0.05 + 319.5, 1e-9);
  EXPECT_NEAR(uv.y(), FocalPx(Vga()) * -0.1 + 239.5, 1e-9);
}

// ------------------------------------------------------------- glare

// A VGA depth map that hits nothing anywhere.
std::vector<float> Sky() { return std::vector<float>(640 * 480, std::numeric_limits<float>::infinity()); }

TEST(ApplyGlare, LorentzianAroundTheSourceAndItsGhost) {
  const PinholeIntrinsics k = Vga();
  const double f = FocalPx(k);
  GlareSource s;
  s.intensity = 4.0;
  s.radius_px = 20.0;
  s.ghost_gain = 0.0;
  // A lamp 10 m ahead that projects exactly onto pixel (400, 100).
  s.position_W = Eigen::Vector3d((400 - 319.5) / f * 10.0, (100 - 239.5) / f * 10.0, 10.0);
  LinearImage image = Flat(640, 480, 1, 0.0f);
  ApplyGlare({s}, Pose::Identity(), k, Sky(), MediumState(), kVisibleWavelengthNm, 200.0, image);
  const auto peak = std::max_element(image.v.begin(), image.v.end());
  EXPECT_EQ(peak - image.v.begin(), 100 * 640 + 400);
  // L = I / (1 + (d / r0)²); float sums: 1e-6 relative.
  EXPECT_NEAR(image.at(100, 400, 0), 4.0, 4.0 * kFloatRel);
  EXPECT_NEAR(image.at(100, 430, 0), 4.0 / (1.0 + 1.5 * 1.5), kFloatRel);
  EXPECT_NEAR(image.at(140, 370, 0), 4.0 / (1.0 + (40.0 * 40.0 + 30.0 * 30.0) / 400.0), kFloatRel);

  // The ghost mirrors through the principal point (319.5, 239.5): (239, 379).
  s.ghost_gain = 0.15;
  LinearImage with_ghost = Flat(640, 480, 1, 0.0f);
  ApplyGlare({s}, Pose::Identity(), k, Sky(), MediumState(), kVisibleWavelengthNm, 200.0, with_ghost);
  const double d2 = 161.0 * 161.0 + 279.0 * 279.0;  // source to ghost, px²
  EXPECT_NEAR(with_ghost.at(379, 239, 0), 0.15 * 4.0 + 4.0 / (1.0 + d2 / 400.0), kFloatRel);

  // Behind the camera: nothing.
  s.position_W.z() = -10.0;
  LinearImage behind = Flat(640, 480, 1, 0.25f);
  ApplyGlare({s}, Pose::Identity(), k, Sky(), MediumState(), kVisibleWavelengthNm, 200.0, behind);
  EXPECT_TRUE(std::all_of(behind.v.begin(), behind.v.end(), [](float x) { return x == 0.25f; }));
}

TEST(ApplyGlare, SunAtInfinityAlongTheAxis) {
  // The camera looks along W +x; a sun in direction +x sits on the principal
  // point, where source and ghost coincide: pixel (319, 239) is √0.5 px off.
  GlareSource sun;
  sun.at_infinity = true;
  sun.position_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  sun.intensity = 2.0;
  sun.radius_px = 10.0;
  sun.ghost_gain = 0.5;
  LinearImage image = Flat(640, 480, 3, 0.0f);
  ApplyGlare({sun}, CameraAlongX(), Vga(), Sky(), MediumState(), kVisibleWavelengthNm, 200.0, image);
  const double expected = (2.0 + 1.0) / (1.0 + 0.5 / 100.0);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(image.at(239, 319, c), expected, 3.0 * kFloatRel);
  // Pointing away from the sun: nothing.
  sun.position_W = Eigen::Vector3d(-1.0, 0.0, 0.0);
  LinearImage away = Flat(640, 480, 3, 0.0f);
  ApplyGlare({sun}, CameraAlongX(), Vga(), Sky(), MediumState(), kVisibleWavelengthNm, 200.0, away);
  EXPECT_TRUE(std::all_of(away.v.begin(), away.v.end(), [](float x) { return x == 0.0f; }));
}

// Only a source in view glares: a lamp behind a wall (the depth at its image
// point nearer than the lamp) and a sun behind any surface give nothing; a
// lamp in front of the wall does. Fog between the camera and the source
// dims the glare by exp(-α d), d the distance to the lamp or, for the sun,
// the far range.
TEST(ApplyGlare, OnlySourcesInViewThroughTheMedium) {
  const PinholeIntrinsics k = Vga();
  const double f = FocalPx(k);
  GlareSource lamp;
  lamp.intensity = 4.0;
  lamp.radius_px = 20.0;
  lamp.ghost_gain = 0.0;
  lamp.position_W = Eigen::Vector3d((400 - 319.5) / f * 10.0, (100 - 239.5) / f * 10.0, 10.0);  // z 10 m
  const auto peak_with = [&](const GlareSource& s, const Pose& X_WC, const std::vector<float>& depth,
                             const MediumState& medium, int row, int col) {
    LinearImage image = Flat(640, 480, 1, 0.0f);
    ApplyGlare({s}, X_WC, k, depth, medium, kVisibleWavelengthNm, 200.0, image);
    return static_cast<double>(image.at(row, col, 0));
  };
  std::vector<float> wall(640 * 480, 8.0f);  // a wall 8 m ahead (z)
  EXPECT_EQ(peak_with(lamp, Pose::Identity(), wall, MediumState(), 100, 400), 0.0);
  std::vector<float> far_wall(640 * 480, 12.0f);
  EXPECT_NEAR(peak_with(lamp, Pose::Identity(), far_wall, MediumState(), 100, 400), 4.0, 4.0 * kFloatRel);

  GlareSource sun;
  sun.at_infinity = true;
  sun.position_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  sun.intensity = 2.0;
  sun.radius_px = 10.0;
  sun.ghost_gain = 0.0;
  std::vector<float> door = Sky();
  door[static_cast<std::size_t>(240 * 640 + 320)] = 150.0f;  // something 150 m off on the sun's pixel
  EXPECT_EQ(peak_with(sun, CameraAlongX(), door, MediumState(), 239, 319), 0.0);

  const double alpha = 0.05;  // 1/m at 550 nm
  const MediumState fog =
      Medium({Volume(MediumKind::kFog, VolumeShape::kEverywhere, alpha)}).At(FromSeconds(1.0));
  const double d_lamp = lamp.position_W.norm();
  EXPECT_NEAR(peak_with(lamp, Pose::Identity(), Sky(), fog, 100, 400), 4.0 * std::exp(-alpha * d_lamp), 1e-5);
  const double on_axis = 2.0 / (1.0 + 0.5 / 100.0);  // pixel (319, 239), √0.5 px off the source
  EXPECT_NEAR(peak_with(sun, CameraAlongX(), Sky(), fog, 239, 319), on_axis * std::exp(-alpha * 200.0), 1e-9);
}

// ------------------------------------------------------------- darkness

TEST(ApplyDarkness, InsideFalloffAndOutside) {
  const PinholeIntrinsics k = Vga();
  const PixelRays rays(k);
  const double f = FocalPx(k), z = 5.0;
  // Camera at p = (1, 2, 3) looking along W +z (C axes = W axes); a flat
  // wall at depth 5 m; surface point p + z (x_n, y_n, 1).
  const Eigen::Vector3d p(1.0, 2.0, 3.0);
  const Pose X_WC = MakePose(Eigen::Matrix3d::Identity(), p);
  DarkRegion dark;
  dark.min_W = p + Eigen::Vector3d(-100.0, -100.0, 4.0);
  dark.max_W = p + Eigen::Vector3d(0.0, 100.0, 6.0);  // the left half (x_C < 0)
  dark.level = 0.2;
  dark.falloff_m = 0.5;
  std::vector<float> depth(640 * 480, static_cast<float>(z));
  depth[static_cast<std::size_t>(10 * 640 + 100)] = std::numeric_limits<float>::infinity();
  LinearImage image = Flat(640, 480, 3, 0.8f);
  ApplyDarkness({dark}, X_WC, rays, depth, image);

  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(image.at(200, 100, c), 0.8 * 0.2, kFloatRel);  // inside
    EXPECT_EQ(image.at(200, 500, c), 0.8f);                     // 1.7 m beyond the face
    EXPECT_EQ(image.at(10, 100, c), 0.8f);                      // sky: no surface to darken
  }
  // Column 340: x = 20.5 / f × 5 = 0.2466 m past the face, half-way into
  // the falloff: level + (1 - level) d / falloff.
  const double d = (340 + 0.5 - 320.0) / f * z;
  EXPECT_NEAR(image.at(200, 340, 1), 0.8 * (0.2 + 0.8 * d / 0.5), kFloatRel);
}

// ------------------------------------------------------------- lens masks

TEST(LensTransmission, RectCircleAndSoftEdge) {
  const CounterRandom random(3, "camera", "dirt");
  LensMask rect;
  rect.shape = LensMask::Shape::kRect;
  rect.u0 = 0.25;
  rect.u1 = 0.5;
  rect.v0 = 0.2;
  rect.v1 = 0.6;
  rect.opacity = 0.7;
  rect.softness = 0.05;  // 5 px on a 100 px tall image
  LensMask circle;
  circle.shape = LensMask::Shape::kCircle;
  circle.cu = 0.75;
  circle.cv = 0.5;
  circle.radius = 0.2;  // 20 px
  circle.opacity = 1.0;
  circle.softness = 0.0;
  const std::vector<float> t = LensTransmission(200, 100, {rect, circle}, LensDirt{}, random);
  ASSERT_EQ(t.size(), 200u * 100u);
  const auto at = [&](int row, int col) { return t[static_cast<std::size_t>(row * 200 + col)]; };
  EXPECT_NEAR(at(40, 70), 0.3, kFloatRel);   // inside the rect: 1 - opacity
  EXPECT_EQ(at(90, 10), 1.0f);               // far from both
  // Pixel centre 102.5 is 2.5 px right of the rect's edge at 100 px: half
  // the softness, so half the cover: 1 - 0.7 × 0.5.
  EXPECT_NEAR(at(40, 102), 0.65, kFloatRel);
  EXPECT_EQ(at(40, 106), 1.0f);              // 6.5 px out: beyond the softness
  EXPECT_EQ(at(50, 150), 0.0f);              // circle centre, opaque
  EXPECT_EQ(at(50, 171), 1.0f);              // 21 px from the centre, hard edge
  EXPECT_EQ(at(50, 168), 0.0f);              // 18 px: inside

  LinearImage image = Flat(200, 100, 3, 0.5f);
  ApplyTransmission(t, image);
  EXPECT_NEAR(image.at(40, 70, 2), 0.15, kFloatRel);
  EXPECT_EQ(image.at(90, 10, 0), 0.5f);
}

TEST(LensTransmission, DirtIsSeeded) {
  LensDirt dirt;
  dirt.count = 12;
  dirt.opacity = 0.5;
  const std::vector<float> a = LensTransmission(160, 120, {}, dirt, CounterRandom(1, "camera", "dirt"));
  const std::vector<float> b = LensTransmission(160, 120, {}, dirt, CounterRandom(1, "camera", "dirt"));
  const std::vector<float> c = LensTransmission(160, 120, {}, dirt, CounterRandom(2, "camera", "dirt"));
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  EXPECT_TRUE(std::all_of(a.begin(), a.end(), [](float x) { return x > 0.0f && x <= 1.0f; }));
  EXPECT_LT(*std::min_element(a.begin(), a.end()), 0.9f);  // some blob is there
  const std::vector<float> clean = LensTransmission(160, 120, {}, LensDirt{}, CounterRandom(1, "camera", "dirt"));
  EXPECT_TRUE(std::all_of(clean.begin(), clean.end(), [](float x) { return x == 1.0f; }));
}

TEST(LensTransmission, RejectsBadOpacityWithMessage) {
  LensMask mask;
  mask.opacity = 1.5;
  try {
    LensTransmission(10, 10, {mask}, LensDirt{}, CounterRandom(1, "camera", "dirt"));
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("lens_masks[0].opacity = 1.5: must be in [0, 1]"));
  }
}

// ------------------------------------------------------------- auto-exposure

// A constant scene of grey light L metered as a 1-channel image.
double Meter(float light, const ExposureSetting& e) {
  return MeteredSignal(Flat(8, 8, 1, light), e, SensorModel{});
}

TEST(AutoExposure, ConvergesGeometricallyFromDark) {
  AutoExposureLimits limits;  // target 0.18, damping 0.5
  AutoExposure ae(limits, ExposureSetting{limits.min_exposure_s, 1.0});
  // Signal = L × P / 0.005 for P = exposure × gain: the log error
  // e = ln(target / s) shrinks by (1 - damping) per frame, exactly, while
  // nothing clips: e_n = e_0 / 2^n from e_0 = ln(0.18 / 0.002) = 4.50.
  const float light = 0.5f;
  const double e0 = std::log(limits.target / Meter(light, ae.current()));
  for (int n = 1; n <= 20; ++n) {
    ae.Update(Meter(light, ae.current()));
    const double e = std::log(limits.target / Meter(light, ae.current()));
    EXPECT_NEAR(e, e0 * std::pow(0.5, n), 1e-9) << n;  // double rounding of logs
    EXPECT_EQ(ae.current().gain, 1.0);  // 0.0018 s needed: exposure alone suffices
  }
  EXPECT_NEAR(Meter(light, ae.current()), limits.target, 1e-5);
}

TEST(AutoExposure, DarkSceneUsesMaxExposureThenGain) {
  AutoExposureLimits limits;
  for (const float light : {0.01f, 1e-5f}) {
    AutoExposure ae(limits);
    for (int n = 0; n < 60; ++n) {
      const ExposureSetting& e = ae.Update(Meter(light, ae.current()));
      EXPECT_GE(e.exposure_s, limits.min_exposure_s);
      EXPECT_LE(e.exposure_s, limits.max_exposure_s);
      EXPECT_GE(e.gain, 1.0);
      EXPECT_LE(e.gain, limits.max_gain);
      if (e.gain > 1.0) {
        EXPECT_EQ(e.exposure_s, limits.max_exposure_s);  // exposure first
      }
    }
    EXPECT_EQ(ae.current().exposure_s, limits.max_exposure_s);
    if (light == 0.01f) {
      // 0.18 = 0.01 × 0.02 / 0.005 × gain → gain 4.5.
      EXPECT_NEAR(ae.current().gain, 4.5, 1e-6);
    } else {
      EXPECT_EQ(ae.current().gain, limits.max_gain);  // needs 45000: clamped
    }
  }
}

TEST(AutoExposure, BrightSceneLowersGainFirstAndIsDeterministic) {
  AutoExposureLimits limits;
  AutoExposure a(limits, ExposureSetting{limits.max_exposure_s, limits.max_gain});
  AutoExposure b(limits, ExposureSetting{limits.max_exposure_s, limits.max_gain});
  for (int n = 0; n < 40; ++n) {
    const ExposureSetting& e = a.Update(Meter(1000.0f, a.current()));
    b.Update(Meter(1000.0f, b.current()));
    EXPECT_EQ(e.exposure_s, b.current().exposure_s);
    EXPECT_EQ(e.gain, b.current().gain);
    if (e.exposure_s < limits.max_exposure_s) {
      EXPECT_EQ(e.gain, 1.0);  // gain went first
    }
  }
  // 1000 × P / 0.005 = 0.18 needs P = 9e-7 s, below the 20 µs limit.
  EXPECT_EQ(a.current().exposure_s, limits.min_exposure_s);
  EXPECT_EQ(a.current().gain, 1.0);
  // A black frame opens up at the damped rate, finitely.
  AutoExposure c(limits);
  EXPECT_GT(c.Update(0.0).exposure_s, 0.005);
}

TEST(AutoExposure, RejectsBadDampingWithMessage) {
  AutoExposureLimits limits;
  limits.damping = 0.0;
  try {
    const AutoExposure ae(limits);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("auto_exposure.damping = 0: must be in (0, 1]"));
  }
}

// ------------------------------------------------------------- accumulate

TEST(Accumulate, WeightedSumAndReshape) {
  LinearImage sum;
  Accumulate(Flat(4, 3, 3, 2.0f), 0.25f, sum);
  Accumulate(Flat(4, 3, 3, 4.0f), 0.75f, sum);
  ASSERT_EQ(sum.v.size(), 36u);
  // 0.25 × 2 + 0.75 × 4 = 3.5, exact in float.
  EXPECT_TRUE(std::all_of(sum.v.begin(), sum.v.end(), [](float x) { return x == 3.5f; }));
  // A different shape starts over from zero.
  Accumulate(Flat(2, 2, 1, 1.0f), 0.5f, sum);
  EXPECT_EQ(sum.width, 2);
  EXPECT_EQ(sum.channels, 1);
  ASSERT_EQ(sum.v.size(), 4u);
  EXPECT_TRUE(std::all_of(sum.v.begin(), sum.v.end(), [](float x) { return x == 0.5f; }));
}

}  // namespace
}  // namespace gauntlet::sensors
