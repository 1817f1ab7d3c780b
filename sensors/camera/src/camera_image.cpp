#include "gauntlet/sensors/camera_image.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "gauntlet/core/error.h"

namespace gauntlet::sensors {
namespace {

std::string Format(double x) {
  std::ostringstream ss;
  ss.precision(9);
  ss << x;
  return ss.str();
}

std::size_t PixelCount(int width, int height) {
  return static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
}

// Shape mismatches between buffers are caller bugs, not bad input.
void CheckSize(bool ok, const char* what) {
  if (!ok) throw std::invalid_argument(std::string("camera image: ") + what);
}

// Rec. 601 luma weights: the grey a mono sensor sees of linear RGB.
constexpr float kLumaR = 0.299f;
constexpr float kLumaG = 0.587f;
constexpr float kLumaB = 0.114f;

// IEC 61966-2-1 sRGB decode of a value c in [0, 1]: linear below 0.04045,
// ((c + 0.055) / 1.055)^2.4 above.
double SrgbDecode(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

const std::array<float, 256>& SrgbTable() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[static_cast<std::size_t>(i)] = static_cast<float>(SrgbDecode(i / 255.0));
    return t;
  }();
  return table;
}

// ---------------------------------------------------------------- distortion

// Eq. of the header: the Brown-Conrady model applied to (x, y), and its
// Jacobian ∂(x_d, y_d)/∂(x, y) (row-major j[0..3]).
void Distort(const DistortionCoefficients& d, double x, double y, double& xd, double& yd, double* j) {
  const double r2 = x * x + y * y;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  xd = x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x);
  yd = y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y;
  if (j != nullptr) {
    const double dradial = d.k1 + r2 * (2.0 * d.k2 + 3.0 * d.k3 * r2);  // ∂radial/∂r²
    j[0] = radial + 2.0 * x * x * dradial + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
    j[1] = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    j[2] = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
    j[3] = radial + 2.0 * y * y * dradial + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
  }
}

std::string DescribeCoefficients(const DistortionCoefficients& d) {
  return "camera.distortion (k1 = " + Format(d.k1) + ", k2 = " + Format(d.k2) + ", p1 = " + Format(d.p1) +
         ", p2 = " + Format(d.p2) + ", k3 = " + Format(d.k3) + ")";
}

// Throws when the radial part folds over before reaching the image corner:
// d r_d / d r = 1 + 3 k1 r² + 5 k2 r⁴ + 7 k3 r⁶ must stay > 0 for every
// undistorted radius r whose r_d = r (1 + k1 r² + k2 r⁴ + k3 r⁶) is still
// inside the image (r_d below the corner's normalised radius).
void CheckNoFoldOver(const DistortionCoefficients& d, double corner_radius) {
  constexpr double kMaxUndistortedRadius = 50.0;  // tan(88.9°): beyond any lens this model describes
  const double step = corner_radius / 4096.0;
  for (double r = step;; r += step) {
    const double r2 = r * r;
    const double slope = 1.0 + r2 * (3.0 * d.k1 + r2 * (5.0 * d.k2 + 7.0 * d.k3 * r2));
    if (slope <= 0.0) {
      throw InputError(DescribeCoefficients(d) + ": folds over inside the image: the distorted radius stops " +
                       "growing at undistorted radius " + Format(r) + " (normalised), before the image corner's " +
                       "radius " + Format(corner_radius));
    }
    const double rd = r * (1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3)));
    if (rd >= corner_radius) return;
    if (r > kMaxUndistortedRadius) {
      throw InputError(DescribeCoefficients(d) + ": the image corner (normalised radius " + Format(corner_radius) +
                       ") needs an undistorted radius beyond " + Format(kMaxUndistortedRadius));
    }
  }
}

// The undistorted (x, y) with Distort(x, y) = (xd, yd): Newton's method with
// step halving on the residual, from the guess in (x, y) (a neighbouring
// pixel's solution, or (xd, yd)). Returns false when it does not converge to
// 1e-9 (normalised) or the Jacobian is singular or flipped there.
bool Undistort(const DistortionCoefficients& d, double xd, double yd, double& x, double& y) {
  constexpr double kTolerance2 = 1e-18;  // (1e-9)²
  constexpr int kMaxIterations = 100;
  double fx = 0.0, fy = 0.0, j[4];
  Distort(d, x, y, fx, fy, j);
  double ex = fx - xd, ey = fy - yd;
  double residual2 = ex * ex + ey * ey;
  for (int it = 0; it < kMaxIterations && residual2 > 1e-26; ++it) {  // 1e-13: far below 1e-9
    const double det = j[0] * j[3] - j[1] * j[2];
    if (!(det > 0.0)) return false;
    const double sx = (j[3] * ex - j[1] * ey) / det;
    const double sy = (j[0] * ey - j[2] * ex) / det;
    double lambda = 1.0;
    double nx = x, ny = y, nres2 = residual2;
    for (int halvings = 0; halvings < 20; ++halvings, lambda *= 0.5) {
      nx = x - lambda * sx;
      ny = y - lambda * sy;
      Distort(d, nx, ny, fx, fy, nullptr);
      nres2 = (fx - xd) * (fx - xd) + (fy - yd) * (fy - yd);
      if (nres2 < residual2) break;
    }
    if (!(nres2 < residual2)) break;  // no further progress at double precision
    x = nx;
    y = ny;
    Distort(d, x, y, fx, fy, j);
    ex = fx - xd;
    ey = fy - yd;
    residual2 = ex * ex + ey * ey;
  }
  return residual2 <= kTolerance2 && j[0] * j[3] - j[1] * j[2] > 0.0;
}

// Bilinear remap of an image with C channels (C fixed at compile time for
// the common cases so the channel loop unrolls).
template <int C>
void RemapBilinear(const LinearImage& src, const std::vector<float>& map_u, const std::vector<float>& map_v,
                   int channels, LinearImage& out) {
  const int c_count = C > 0 ? C : channels;
  const std::size_t row_stride = static_cast<std::size_t>(src.width) * static_cast<std::size_t>(c_count);
  const float* s = src.v.data();
  float* o = out.v.data();
  const std::size_t n = map_u.size();
  for (std::size_t i = 0; i < n; ++i) {
    const float u = map_u[i], v = map_v[i];
    // Maps stay ≥ 2 px inside the canvas, so truncation is floor.
    const int u0 = static_cast<int>(u), v0 = static_cast<int>(v);
    const float a = u - static_cast<float>(u0), b = v - static_cast<float>(v0);
    const float* p00 = s + static_cast<std::size_t>(v0) * row_stride +
                       static_cast<std::size_t>(u0) * static_cast<std::size_t>(c_count);
    const float* p01 = p00 + c_count;
    const float* p10 = p00 + row_stride;
    const float* p11 = p10 + c_count;
    const float w00 = (1.0f - a) * (1.0f - b), w01 = a * (1.0f - b), w10 = (1.0f - a) * b, w11 = a * b;
    for (int c = 0; c < c_count; ++c) {
      o[c] = w00 * p00[c] + w01 * p01[c] + w10 * p10[c] + w11 * p11[c];
    }
    o += c_count;
  }
}

// ---------------------------------------------------------------- lens masks

void CheckUnit(double value, const std::string& field) {
  if (!(value >= 0.0 && value <= 1.0)) throw InputError(field + " = " + Format(value) + ": must be in [0, 1]");
}
void CheckNonNegative(double value, const std::string& field) {
  if (!(value >= 0.0)) throw InputError(field + " = " + Format(value) + ": must be >= 0");
}

// Multiplies `t` by 1 - opacity · coverage(d) over the pixels whose centres
// lie within `reach` px of the box [x0, x1] × [y0, y1] (px), where d is the
// centre's distance to the shape by `distance(px, py)` and coverage(d) comes
// from `coverage`.
template <typename Distance, typename Coverage>
void Rasterise(int width, int height, double x0, double y0, double x1, double y1, double reach, double opacity,
               Distance distance, Coverage coverage, std::vector<float>& t) {
  const int c0 = std::max(0, static_cast<int>(std::floor(x0 - reach - 0.5)));
  const int c1 = std::min(width - 1, static_cast<int>(std::ceil(x1 + reach - 0.5)));
  const int r0 = std::max(0, static_cast<int>(std::floor(y0 - reach - 0.5)));
  const int r1 = std::min(height - 1, static_cast<int>(std::ceil(y1 + reach - 0.5)));
  for (int row = r0; row <= r1; ++row) {
    const double py = row + 0.5;
    float* line = t.data() + static_cast<std::size_t>(row) * static_cast<std::size_t>(width);
    for (int col = c0; col <= c1; ++col) {
      const double cover = coverage(distance(col + 0.5, py));
      if (cover > 0.0) line[col] *= static_cast<float>(1.0 - opacity * cover);
    }
  }
}

// ---------------------------------------------------------------- sensor

// 8-bit encoder of a clipped linear signal x: round(255 x^(1/gamma)) by
// thresholds, exact and without a pow per pixel. Byte b is the largest with
// threshold[b] = ((b - 0.5) / 255)^gamma ≤ x; `start` tabulates that byte
// at x = k / kBins so the search steps up only a few thresholds.
class Encoder {
 public:
  explicit Encoder(double gamma) {
    threshold_[0] = 0.0f;
    for (int b = 1; b < 256; ++b) {
      threshold_[static_cast<std::size_t>(b)] = static_cast<float>(std::pow((b - 0.5) / 255.0, gamma));
    }
    int b = 0;
    for (int k = 0; k <= kBins; ++k) {
      const float x = static_cast<float>(k) / static_cast<float>(kBins);
      while (b < 255 && threshold_[static_cast<std::size_t>(b + 1)] <= x) ++b;
      start_[static_cast<std::size_t>(k)] = static_cast<std::uint8_t>(b);
    }
  }
  std::uint8_t operator()(float x) const {
    if (!(x > 0.0f)) return 0;  // also NaN
    if (x >= 1.0f) return 255;
    int b = start_[static_cast<std::size_t>(x * static_cast<float>(kBins))];
    while (b < 255 && threshold_[static_cast<std::size_t>(b + 1)] <= x) ++b;
    return static_cast<std::uint8_t>(b);
  }

 private:
  static constexpr int kBins = 4096;
  std::array<float, 256> threshold_{};
  std::array<std::uint8_t, kBins + 1> start_{};
};

// Noisy, clipped, encoded sample of signal x with standard normal deviate z:
// var = read² + gain x / full_well (Poisson-Gaussian, Gaussian approximation).
struct NoisySample {
  float read2;
  float shot;  // gain / full_well_e
  const Encoder* encode;
  std::uint8_t operator()(float x, double z) const {
    const float var = read2 + shot * std::max(x, 0.0f);
    return (*encode)(x + std::sqrt(var) * static_cast<float>(z));
  }
};

// Expose for any light-to-output channel layout: `signal(i)` is the
// noise-free signal of output element i. Deviates come in pairs: elements
// 2j and 2j + 1 take NormalPair(base + j).
// The pairs are drawn a batch at a time (CounterRandom::NormalPairs, the
// same bits as one by one).
template <typename Signal>
void ExposeElements(std::size_t n, std::uint64_t base, const CounterRandom& random, const NoisySample& sample,
                    Signal signal, std::uint8_t* out) {
  constexpr std::size_t kBatch = 256;  // pairs: 4 KiB of deviates, in L1
  double first[kBatch], second[kBatch];
  for (std::size_t begin = 0; begin < n; begin += 2 * kBatch) {
    const std::size_t end = std::min(n, begin + 2 * kBatch);
    random.NormalPairs(base + begin / 2, 1, (end - begin + 1) / 2, first, second);
    std::size_t i = begin;
    for (; i + 1 < end; i += 2) {
      out[i] = sample(signal(i), first[(i - begin) / 2]);
      out[i + 1] = sample(signal(i + 1), second[(i - begin) / 2]);
    }
    if (i < end) out[i] = sample(signal(i), first[(i - begin) / 2]);
  }
}

}  // namespace

// ---------------------------------------------------------------- images

void LinearImage::Resize(int w, int h, int c) {
  width = w;
  height = h;
  channels = c;
  v.resize(PixelCount(w, h) * static_cast<std::size_t>(c));
}

void LinearFromRender(const RenderedImage& render, float scale, LinearImage& out) {
  const std::size_t n = PixelCount(render.width, render.height) * 3;
  CheckSize(render.rgb.size() == n, "LinearFromRender: rgb size != width * height * 3");
  std::array<float, 256> table = SrgbTable();
  for (float& value : table) value *= scale;
  out.Resize(render.width, render.height, 3);
  const std::uint8_t* in = render.rgb.data();
  float* o = out.v.data();
  for (std::size_t i = 0; i < n; ++i) o[i] = table[in[i]];
}

void Accumulate(const LinearImage& in, float weight, LinearImage& out) {
  if (out.width != in.width || out.height != in.height || out.channels != in.channels ||
      out.v.size() != in.v.size()) {
    out.Resize(in.width, in.height, in.channels);
    std::fill(out.v.begin(), out.v.end(), 0.0f);
  }
  const float* a = in.v.data();
  float* o = out.v.data();
  const std::size_t n = in.v.size();
  for (std::size_t i = 0; i < n; ++i) o[i] += weight * a[i];
}

// ---------------------------------------------------------------- rays

PixelRays::PixelRays(const PinholeIntrinsics& k) : width_(k.width), height_(k.height) {
  k.Validate();
  const double fx = k.fx(), fy = k.fy(), cx = k.cx(), cy = k.cy();
  const std::size_t n = PixelCount(width_, height_);
  dir_C_.resize(n);
  length_per_depth_.resize(n);
  std::size_t i = 0;
  for (int row = 0; row < height_; ++row) {
    const double y = (row + 0.5 - cy) / fy;
    for (int col = 0; col < width_; ++col, ++i) {
      const double x = (col + 0.5 - cx) / fx;
      // The ray (x, y, 1) has length sqrt(x² + y² + 1) per unit of z.
      const double norm = std::sqrt(x * x + y * y + 1.0);
      dir_C_[i] = Eigen::Vector3d(x / norm, y / norm, 1.0 / norm).cast<float>();
      length_per_depth_[i] = static_cast<float>(norm);
    }
  }
}

const Eigen::Vector3f& PixelRays::dir_C(int row, int col) const {
  return dir_C_[static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(col)];
}

float PixelRays::length_per_depth(int row, int col) const {
  return length_per_depth_[static_cast<std::size_t>(row) * static_cast<std::size_t>(width_) +
                           static_cast<std::size_t>(col)];
}

// ---------------------------------------------------------------- darkness

void ApplyDarkness(const std::vector<DarkRegion>& regions, const Pose& X_WC, const PixelRays& rays,
                   const std::vector<float>& depth_m, LinearImage& image) {
  if (regions.empty()) return;
  const std::size_t n = PixelCount(image.width, image.height);
  CheckSize(rays.width() == image.width && rays.height() == image.height, "ApplyDarkness: rays != image size");
  CheckSize(depth_m.size() == n, "ApplyDarkness: depth size != image pixels");
  const Eigen::Matrix3d R_WC = X_WC.linear();
  const Eigen::Vector3d p_WC = X_WC.translation();
  const int channels = image.channels;
  float* px = image.v.data();
  std::size_t i = 0;
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col, ++i, px += channels) {
      const float z = depth_m[i];
      if (!(z > 0.0f) || !std::isfinite(z)) continue;  // no surface: the sky keeps its light
      const double length = static_cast<double>(z) * rays.length_per_depth(row, col);
      const Eigen::Vector3d p_W = p_WC + R_WC * (rays.dir_C(row, col).cast<double>() * length);
      double factor = 1.0;
      for (const DarkRegion& r : regions) {
        // Euclidean distance from the point to the box (0 inside).
        const Eigen::Vector3d outside = (r.min_W - p_W).cwiseMax(p_W - r.max_W).cwiseMax(0.0);
        const double d = outside.norm();
        if (d <= 0.0) {
          factor *= r.level;
        } else if (d < r.falloff_m) {
          factor *= r.level + (1.0 - r.level) * (d / r.falloff_m);
        }
      }
      if (factor == 1.0) continue;
      const float f = static_cast<float>(factor);
      for (int c = 0; c < channels; ++c) px[c] *= f;
    }
  }
}

// ---------------------------------------------------------------- haze

void ApplyHaze(const MediumState& medium, const Pose& X_WC, const PixelRays& rays,
               const std::vector<float>& depth_m, const Eigen::Vector3f& airlight, double wavelength_nm,
               double max_range_m, LinearImage& image, std::vector<float>* transmittance) {
  const std::size_t n = PixelCount(image.width, image.height);
  if (medium.empty()) {
    if (transmittance != nullptr) transmittance->assign(n, 1.0f);
    return;
  }
  CheckSize(rays.width() == image.width && rays.height() == image.height, "ApplyHaze: rays != image size");
  CheckSize(depth_m.size() == n, "ApplyHaze: depth size != image pixels");
  if (transmittance != nullptr) transmittance->resize(n);
  const Eigen::Matrix3d R_WC = X_WC.linear();
  const Eigen::Vector3d p_WC = X_WC.translation();
  const int channels = image.channels;
  const float a[3] = {airlight[0], channels == 3 ? airlight[1] : airlight[0],
                      channels == 3 ? airlight[2] : airlight[0]};
  float* px = image.v.data();
  std::size_t i = 0;
  for (int row = 0; row < image.height; ++row) {
    for (int col = 0; col < image.width; ++col, ++i, px += channels) {
      const float z = depth_m[i];
      // Ray length, not z depth; the sky integrates to max_range_m.
      const double length =
          std::isfinite(z) ? static_cast<double>(z) * rays.length_per_depth(row, col) : max_range_m;
      const Eigen::Vector3d dir_W = R_WC * rays.dir_C(row, col).cast<double>();
      const double tau = medium.OpticalDepth(p_WC, dir_W, length, wavelength_nm);
      const float t = static_cast<float>(std::exp(-tau));
      if (transmittance != nullptr) (*transmittance)[i] = t;
      // Koschmieder: I = J t + A (1 - t).
      for (int c = 0; c < channels; ++c) px[c] = px[c] * t + a[c] * (1.0f - t);
    }
  }
}

// ---------------------------------------------------------------- glare

void ApplyGlare(const std::vector<GlareSource>& sources, const Pose& X_WC, const PinholeIntrinsics& k,
                const std::vector<float>& depth_m, const MediumState& medium, double wavelength_nm,
                double max_range_m, LinearImage& image) {
  if (sources.empty()) return;
  const std::size_t pixels = static_cast<std::size_t>(image.width) * static_cast<std::size_t>(image.height);
  if (depth_m.size() != pixels) {
    throw std::invalid_argument("ApplyGlare: depth has " + std::to_string(depth_m.size()) + " values for " +
                                std::to_string(image.width) + " x " + std::to_string(image.height) + " pixels");
  }
  const double fx = k.fx(), fy = k.fy(), cx = k.cx(), cy = k.cy();
  const Eigen::Matrix3d R_CW = X_WC.linear().transpose();
  const int channels = image.channels;
  for (const GlareSource& s : sources) {
    const Eigen::Vector3d p_C =
        s.at_infinity ? Eigen::Vector3d(R_CW * s.position_W) : Eigen::Vector3d(X_WC.inverse() * s.position_W);
    if (!(p_C.z() > 0.0) || !(s.intensity > 0.0) || !(s.radius_px > 0.0)) continue;
    // Image point, px with pixel centres at integers (camera_renderer.h).
    const double u = fx * p_C.x() / p_C.z() + cx - 0.5;
    const double v = fy * p_C.y() / p_C.z() + cy - 0.5;
    if (u < -0.5 || u > image.width - 0.5 || v < -0.5 || v > image.height - 0.5) continue;
    // In view: nothing nearer than the source at its image point (for the
    // sun: sky there).
    const int col_s = std::clamp(static_cast<int>(std::lround(u)), 0, image.width - 1);
    const int row_s = std::clamp(static_cast<int>(std::lround(v)), 0, image.height - 1);
    const float z_hit = depth_m[static_cast<std::size_t>(row_s) * static_cast<std::size_t>(image.width) +
                                static_cast<std::size_t>(col_s)];
    if (std::isfinite(z_hit) && (s.at_infinity || static_cast<double>(z_hit) < p_C.z())) continue;
    double transmittance = 1.0;
    if (!medium.empty()) {
      const double distance = s.at_infinity ? max_range_m : p_C.norm();
      const Eigen::Vector3d dir_W = X_WC.linear() * p_C.normalized();
      transmittance = std::exp(-medium.OpticalDepth(X_WC.translation(), dir_W, distance, wavelength_nm));
    }
    // The ghost mirrors the source through the principal point.
    const float gu = static_cast<float>(2.0 * (cx - 0.5) - u), gv = static_cast<float>(2.0 * (cy - 0.5) - v);
    const float su = static_cast<float>(u), sv = static_cast<float>(v);
    const float peak = static_cast<float>(s.intensity * transmittance);
    const float ghost_peak = static_cast<float>(s.intensity * transmittance * s.ghost_gain);
    const float inv_r2 = static_cast<float>(1.0 / (s.radius_px * s.radius_px));
    float* px = image.v.data();
    for (int row = 0; row < image.height; ++row) {
      const float dy = static_cast<float>(row) - sv, gdy = static_cast<float>(row) - gv;
      const float dy2 = dy * dy * inv_r2, gdy2 = gdy * gdy * inv_r2;
      for (int col = 0; col < image.width; ++col, px += channels) {
        const float dx = static_cast<float>(col) - su, gdx = static_cast<float>(col) - gu;
        // L = I / (1 + (d / r0)²) for the source and its ghost.
        const float glare = peak / (1.0f + dx * dx * inv_r2 + dy2) + ghost_peak / (1.0f + gdx * gdx * inv_r2 + gdy2);
        for (int c = 0; c < channels; ++c) px[c] += glare;
      }
    }
  }
}

// ---------------------------------------------------------------- distortion

Distortion::Distortion(const PinholeIntrinsics& output, const DistortionCoefficients& d)
    : output_(output), render_(output), d_(d) {
  output.Validate();
  if (d.none()) return;  // the render is the image: Apply copies
  const double fx = output.fx(), fy = output.fy(), cx = output.cx(), cy = output.cy();
  CheckNoFoldOver(d, std::hypot(cx / fx, cy / fy));

  // Each output pixel centre's undistorted normalised point.
  const std::size_t n = PixelCount(output.width, output.height);
  std::vector<double> xs(n), ys(n);
  double max_x = 0.0, max_y = 0.0;
  std::size_t i = 0;
  for (int row = 0; row < output.height; ++row) {
    const double yd = (row + 0.5 - cy) / fy;
    for (int col = 0; col < output.width; ++col, ++i) {
      const double xd = (col + 0.5 - cx) / fx;
      // Start from the left neighbour's solution: a pixel away, so Newton
      // needs a step or two.
      xs[i] = col > 0 ? xs[i - 1] + 1.0 / fx : xd;
      ys[i] = col > 0 ? ys[i - 1] : yd;
      if (!Undistort(d, xd, yd, xs[i], ys[i])) {
        throw InputError(DescribeCoefficients(d) + ": cannot be inverted at pixel (" + std::to_string(col) + ", " +
                         std::to_string(row) + "): the model folds over inside the image");
      }
      max_x = std::max(max_x, std::abs(xs[i]));
      max_y = std::max(max_y, std::abs(ys[i]));
    }
  }

  // A canvas centred on the principal point (cx = width / 2) with the same
  // focal length, covering every mapped point with a 2 px margin so that the
  // bilinear footprint stays inside: |u_r - (W/2 - 0.5)| ≤ max_x fx needs
  // W/2 ≥ max_x fx + 2.5.
  const double half_w = std::ceil(max_x * fx + 2.5), half_h = std::ceil(max_y * fy + 2.5);
  if (half_w > 4096.0 || half_h > 4096.0) {
    throw InputError(DescribeCoefficients(d) + ": needs a render canvas of " + Format(2.0 * half_w) + " x " +
                     Format(2.0 * half_h) + " px, over the 8192 px limit");
  }
  render_.width = 2 * static_cast<int>(half_w);
  render_.height = 2 * static_cast<int>(half_h);
  render_.fovy_deg = 2.0 * std::atan(half_h / fy) * 180.0 / std::numbers::pi;
  render_.Validate();

  const double fr = render_.fx(), fry = render_.fy(), cxr = render_.cx(), cyr = render_.cy();
  map_u_.resize(n);
  map_v_.resize(n);
  for (i = 0; i < n; ++i) {
    map_u_[i] = static_cast<float>(fr * xs[i] + cxr - 0.5);
    map_v_[i] = static_cast<float>(fry * ys[i] + cyr - 0.5);
  }
}

Eigen::Vector2d Distortion::Project(const Eigen::Vector3d& p_C) const {
  double xd = 0.0, yd = 0.0;
  Distort(d_, p_C.x() / p_C.z(), p_C.y() / p_C.z(), xd, yd, nullptr);
  return {output_.fx() * xd + output_.cx() - 0.5, output_.fy() * yd + output_.cy() - 0.5};
}

void Distortion::Apply(const LinearImage& render, LinearImage& out) const {
  CheckSize(render.width == render_.width && render.height == render_.height &&
                render.v.size() == PixelCount(render.width, render.height) * static_cast<std::size_t>(render.channels),
            "Distortion::Apply: render size != render_intrinsics()");
  out.Resize(output_.width, output_.height, render.channels);
  if (map_u_.empty()) {
    std::copy(render.v.begin(), render.v.end(), out.v.begin());
    return;
  }
  switch (render.channels) {
    case 3: RemapBilinear<3>(render, map_u_, map_v_, 3, out); break;
    case 1: RemapBilinear<1>(render, map_u_, map_v_, 1, out); break;
    default: RemapBilinear<0>(render, map_u_, map_v_, render.channels, out); break;
  }
}

void Distortion::ApplyDepth(const std::vector<float>& render_depth, std::vector<float>& out) const {
  CheckSize(render_depth.size() == PixelCount(render_.width, render_.height),
            "Distortion::ApplyDepth: depth size != render_intrinsics() pixels");
  if (map_u_.empty()) {
    out = render_depth;
    return;
  }
  // Nearest sample: depth must not blend foreground into background. The
  // z depth is that of the same frame C, so it carries over unchanged.
  const std::size_t n = map_u_.size();
  out.resize(n);
  const std::size_t stride = static_cast<std::size_t>(render_.width);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t col = static_cast<std::size_t>(map_u_[i] + 0.5f);
    const std::size_t row = static_cast<std::size_t>(map_v_[i] + 0.5f);
    out[i] = render_depth[row * stride + col];
  }
}

// ---------------------------------------------------------------- lens masks

std::vector<float> LensTransmission(int width, int height, const std::vector<LensMask>& masks,
                                    const LensDirt& dirt, const CounterRandom& random) {
  if (width < 1 || height < 1) {
    throw InputError("LensTransmission: image size " + std::to_string(width) + " x " + std::to_string(height) +
                     ": must be at least 1 x 1");
  }
  std::vector<float> t(PixelCount(width, height), 1.0f);
  const double w = width, h = height;
  for (std::size_t m = 0; m < masks.size(); ++m) {
    const LensMask& mask = masks[m];
    const std::string field = "lens_masks[" + std::to_string(m) + "]";
    CheckUnit(mask.opacity, field + ".opacity");
    CheckNonNegative(mask.softness, field + ".softness");
    const double soft = mask.softness * h;  // px
    // Linear blend from full cover at the edge to none at `soft` outside.
    const auto coverage = [soft](double dist) {
      if (dist <= 0.0) return 1.0;
      return dist < soft ? 1.0 - dist / soft : 0.0;
    };
    if (mask.shape == LensMask::Shape::kRect) {
      if (!(mask.u0 <= mask.u1) || !(mask.v0 <= mask.v1)) {
        throw InputError(field + " (u0, v0, u1, v1) = (" + Format(mask.u0) + ", " + Format(mask.v0) + ", " +
                         Format(mask.u1) + ", " + Format(mask.v1) + "): must have u0 <= u1 and v0 <= v1");
      }
      const double x0 = mask.u0 * w, x1 = mask.u1 * w, y0 = mask.v0 * h, y1 = mask.v1 * h;
      const auto distance = [=](double px, double py) {
        return std::hypot(std::max({x0 - px, 0.0, px - x1}), std::max({y0 - py, 0.0, py - y1}));
      };
      Rasterise(width, height, x0, y0, x1, y1, soft, mask.opacity, distance, coverage, t);
    } else {
      if (!(mask.radius > 0.0)) {
        throw InputError(field + ".radius = " + Format(mask.radius) + ": must be > 0");
      }
      const double ccx = mask.cu * w, ccy = mask.cv * h, radius = mask.radius * h;
      const auto distance = [=](double px, double py) { return std::hypot(px - ccx, py - ccy) - radius; };
      Rasterise(width, height, ccx - radius, ccy - radius, ccx + radius, ccy + radius, soft, mask.opacity,
                distance, coverage, t);
    }
  }

  if (dirt.count < 0) throw InputError("lens_dirt.count = " + std::to_string(dirt.count) + ": must be >= 0");
  if (dirt.count == 0) return t;
  CheckUnit(dirt.opacity, "lens_dirt.opacity");
  if (!(dirt.radius_min > 0.0 && dirt.radius_min <= dirt.radius_max)) {
    throw InputError("lens_dirt (radius_min, radius_max) = (" + Format(dirt.radius_min) + ", " +
                     Format(dirt.radius_max) + "): must have 0 < radius_min <= radius_max");
  }
  for (int j = 0; j < dirt.count; ++j) {
    // Blob j draws values 3j, 3j + 1, 3j + 2: centre and radius.
    const std::uint64_t key = 3 * static_cast<std::uint64_t>(j);
    const double bx = random.Uniform(key) * w, by = random.Uniform(key + 1) * h;
    const double radius = (dirt.radius_min + (dirt.radius_max - dirt.radius_min) * random.Uniform(key + 2)) * h;
    const auto distance = [=](double px, double py) { return std::hypot(px - bx, py - by); };
    // A soft blob: coverage (1 - (d / R)²)², smooth at the rim.
    const auto coverage = [radius](double dist) {
      if (dist >= radius) return 0.0;
      const double q = 1.0 - (dist / radius) * (dist / radius);
      return q * q;
    };
    Rasterise(width, height, bx - radius, by - radius, bx + radius, by + radius, 0.0, dirt.opacity, distance,
              coverage, t);
  }
  return t;
}

void ApplyTransmission(const std::vector<float>& transmission, LinearImage& image) {
  const std::size_t n = PixelCount(image.width, image.height);
  CheckSize(transmission.size() == n, "ApplyTransmission: transmission size != image pixels");
  const int channels = image.channels;
  float* px = image.v.data();
  for (std::size_t i = 0; i < n; ++i, px += channels) {
    const float t = transmission[i];
    for (int c = 0; c < channels; ++c) px[c] *= t;
  }
}

// ---------------------------------------------------------------- sensor

void Expose(const LinearImage& light, const ExposureSetting& exposure, const SensorModel& sensor,
            const CounterRandom& random, std::uint64_t frame_key, int out_channels, std::vector<std::uint8_t>& out) {
  if (out_channels != 1 && out_channels != 3) {
    throw InputError("camera.channels = " + std::to_string(out_channels) + ": must be 1 or 3");
  }
  if (!(sensor.gamma > 0.0)) throw InputError("sensor.gamma = " + Format(sensor.gamma) + ": must be > 0");
  if (!(sensor.full_well_e > 0.0)) {
    throw InputError("sensor.full_well_e = " + Format(sensor.full_well_e) + ": must be > 0");
  }
  if (!(sensor.reference_exposure_s > 0.0)) {
    throw InputError("sensor.reference_exposure_s = " + Format(sensor.reference_exposure_s) + ": must be > 0");
  }
  const int in_channels = light.channels;
  CheckSize(in_channels == 1 || in_channels == 3, "Expose: light must have 1 or 3 channels");
  const std::size_t pixels = PixelCount(light.width, light.height);
  CheckSize(light.v.size() == pixels * static_cast<std::size_t>(in_channels), "Expose: light size");

  const float scale = static_cast<float>(exposure.exposure_s / sensor.reference_exposure_s * exposure.gain);
  const Encoder encoder(sensor.gamma);
  const NoisySample sample{static_cast<float>(sensor.read_noise * sensor.read_noise),
                           static_cast<float>(exposure.gain / sensor.full_well_e), &encoder};
  const std::size_t n = pixels * static_cast<std::size_t>(out_channels);
  const std::uint64_t base = frame_key * static_cast<std::uint64_t>(n);
  out.resize(n);
  const float* in = light.v.data();
  if (in_channels == out_channels) {
    ExposeElements(n, base, random, sample, [in, scale](std::size_t i) { return scale * in[i]; }, out.data());
  } else if (out_channels == 1) {
    // A mono sensor sees the luma of linear RGB.
    ExposeElements(
        n, base, random, sample,
        [in, scale](std::size_t i) {
          const float* p = in + 3 * i;
          return scale * (kLumaR * p[0] + kLumaG * p[1] + kLumaB * p[2]);
        },
        out.data());
  } else {
    // Grey light on an RGB sensor: each channel sees the grey, noise apart.
    ExposeElements(n, base, random, sample, [in, scale](std::size_t i) { return scale * in[i / 3]; }, out.data());
  }
}

double MeteredSignal(const LinearImage& light, const ExposureSetting& exposure, const SensorModel& sensor) {
  const std::size_t pixels = PixelCount(light.width, light.height);
  if (pixels == 0) return 0.0;
  const double scale = exposure.exposure_s / sensor.reference_exposure_s * exposure.gain;
  const float* p = light.v.data();
  double sum = 0.0;
  if (light.channels == 3) {
    for (std::size_t i = 0; i < pixels; ++i, p += 3) {
      sum += std::min(scale * (kLumaR * p[0] + kLumaG * p[1] + kLumaB * p[2]), 1.0);
    }
  } else {
    for (std::size_t i = 0; i < pixels; ++i, p += light.channels) sum += std::min(scale * p[0], 1.0);
  }
  return sum / static_cast<double>(pixels);
}

// ---------------------------------------------------------------- auto-exposure

AutoExposure::AutoExposure(const AutoExposureLimits& limits, const ExposureSetting& start)
    : limits_(limits), current_(start) {
  const auto reject = [](const std::string& field, double value, const std::string& rule) {
    throw InputError("auto_exposure." + field + " = " + Format(value) + ": " + rule);
  };
  if (!(limits.target > 0.0 && limits.target < 1.0)) reject("target", limits.target, "must be in (0, 1)");
  if (!(limits.min_exposure_s > 0.0)) reject("min_exposure_s", limits.min_exposure_s, "must be > 0");
  if (!(limits.max_exposure_s >= limits.min_exposure_s)) {
    reject("max_exposure_s", limits.max_exposure_s, "must be >= min_exposure_s (" + Format(limits.min_exposure_s) + ")");
  }
  if (!(limits.max_gain >= 1.0)) reject("max_gain", limits.max_gain, "must be >= 1");
  if (!(limits.damping > 0.0 && limits.damping <= 1.0)) reject("damping", limits.damping, "must be in (0, 1]");
  current_.exposure_s = std::clamp(start.exposure_s, limits.min_exposure_s, limits.max_exposure_s);
  current_.gain = std::clamp(start.gain, 1.0, limits.max_gain);
}

const ExposureSetting& AutoExposure::Update(double signal) {
  // A black frame carries no scale; meter it as a tiny signal so the
  // controller opens up at its damped rate until the limits stop it.
  constexpr double kFloor = 1e-9;
  const double metered = signal > kFloor ? signal : kFloor;
  const double product = current_.exposure_s * current_.gain;
  // Damped step in log space: log P' = log P + damping (log target - log s).
  const double wanted = product * std::exp(limits_.damping * (std::log(limits_.target) - std::log(metered)));
  const double next = std::clamp(wanted, limits_.min_exposure_s, limits_.max_exposure_s * limits_.max_gain);
  // Exposure time first (less noise per unit of signal), then gain.
  current_.exposure_s = std::min(next, limits_.max_exposure_s);
  current_.gain = std::clamp(next / current_.exposure_s, 1.0, limits_.max_gain);
  return current_;
}

}  // namespace gauntlet::sensors
