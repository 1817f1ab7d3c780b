// The participating medium shared by every sensor (DESIGN §3). See medium.h.
//
// A ray query intersects each live volume exactly (slab test for boxes,
// quadratics for spheres and cylinders), splits a falloff band into steps of
// at most falloff_m / 8 with α at each step's midpoint, and, when volumes
// overlap, merges the breakpoints of all of them so the pieces returned do not
// overlap and their α add. OpticalDepth walks the same pieces as Segments, so
// the two agree to rounding.
#include "gauntlet/sensors/medium.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "gauntlet/core/error.h"

namespace gauntlet::sensors {
namespace {

constexpr double kLn20 = 2.99573227355399099;  // ln 20: MOR at 5 % contrast
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// A falloff band is cut into steps of at most falloff_m / kFalloffSteps.
constexpr double kFalloffSteps = 8.0;

// ------------------------------------------------------------ validation

std::string FormatValue(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

// Throws "name.field = value: rule".
[[noreturn]] void Reject(const MediumVolume& v, const std::string& field, const std::string& value,
                         const std::string& rule) {
  const std::string name = v.name.empty() ? std::string("medium volume") : v.name;
  throw InputError(SourceLocation{}, name + "." + field, value, rule);
}

void CheckFinite(const MediumVolume& v, const std::string& field, double value) {
  if (!std::isfinite(value)) Reject(v, field, FormatValue(value), "must be finite");
}

void CheckNonNegative(const MediumVolume& v, const std::string& field, double value) {
  CheckFinite(v, field, value);
  if (value < 0.0) Reject(v, field, FormatValue(value), "must be >= 0");
}

void CheckPositive(const MediumVolume& v, const std::string& field, double value) {
  CheckFinite(v, field, value);
  if (value <= 0.0) Reject(v, field, FormatValue(value), "must be > 0");
}

void CheckFiniteVector(const MediumVolume& v, const std::string& field, const Eigen::Vector3d& x) {
  if (!x.allFinite()) {
    std::ostringstream value;
    value << "[" << x.x() << ", " << x.y() << ", " << x.z() << "]";
    Reject(v, field, value.str(), "must be finite");
  }
}

// The smallest distance from the centre to the boundary, m (∞ for kEverywhere).
double SmallestHalfSize(const MediumVolume& v) {
  switch (v.shape) {
    case VolumeShape::kBox:
      return v.half_extents_m.minCoeff();
    case VolumeShape::kSphere:
      return v.radius_m;
    case VolumeShape::kCylinder:
      return std::min(v.radius_m, v.half_height_m);
    case VolumeShape::kEverywhere:
      break;
  }
  return kInfinity;
}

// ------------------------------------------------------------ time profile

// Density scale in [0, 1] at t in [from, to): linear rise over ramp_in_s from
// `from`, linear fall over ramp_out_s to `to` (Validate keeps the ramps apart).
double DensityScale(const MediumVolume& v, Timestamp t) {
  const double since_from_s = ToSeconds(t - v.from);
  const double until_to_s = ToSeconds(v.to - t);
  double scale = 1.0;
  if (v.ramp_in_s > 0.0) scale = std::min(scale, since_from_s / v.ramp_in_s);
  if (v.ramp_out_s > 0.0) scale = std::min(scale, until_to_s / v.ramp_out_s);
  return std::clamp(scale, 0.0, 1.0);
}

// Kim's exponent q of the visibility V in km (DESIGN §3).
double KimExponent(double visibility_km) {
  if (visibility_km > 50.0) return 1.6;
  if (visibility_km > 6.0) return 1.3;
  if (visibility_km > 1.0) return 0.16 * visibility_km + 0.34;
  if (visibility_km > 0.5) return visibility_km - 0.5;
  return 0.0;
}

// ------------------------------------------------------------ ray geometry

// Ray parameters [t0, t1] (m along a unit direction); empty when t1 <= t0.
struct Interval {
  double t0 = -kInfinity;
  double t1 = kInfinity;
  bool empty() const { return !(t1 > t0); }
};

constexpr Interval kNoInterval{0.0, 0.0};

Interval Intersect(const Interval& a, const Interval& b) {
  return {std::max(a.t0, b.t0), std::min(a.t1, b.t1)};
}

// The parameters t where origin + t dir lies in [lo, hi] along one axis. A
// direction component that is 0 (or subnormal, whose reciprocal overflows) is
// parallel to the slab: all of the line or none of it, never a NaN from 0 · ∞.
Interval Slab(double origin, double dir, double lo, double hi) {
  if (std::abs(dir) < std::numeric_limits<double>::min()) {
    return (origin < lo || origin > hi) ? kNoInterval : Interval{};
  }
  const double inv = 1.0 / dir;
  const double ta = (lo - origin) * inv;
  const double tb = (hi - origin) * inv;
  return ta < tb ? Interval{ta, tb} : Interval{tb, ta};
}

// The inside of a quadric along the line, a t² + 2 b t + c <= 0, given
// disc = b² - a c computed by the caller without cancellation. The roots use
// q = -(b + sign(b) √disc), t = q / a and c / q, which lose nothing when one
// root is small; empty when the line misses or only touches.
Interval QuadraticInside(double a, double b, double c, double disc) {
  if (!(disc > 0.0)) return kNoInterval;
  const double q = -(b + std::copysign(std::sqrt(disc), b));
  if (q == 0.0) return kNoInterval;
  const double ta = q / a;
  const double tb = c / q;
  return ta < tb ? Interval{ta, tb} : Interval{tb, ta};
}

// Kay-Kajiya slab test of the axis-aligned box centre ± half.
Interval RayBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& center,
                const Eigen::Vector3d& half) {
  Interval t;
  for (int i = 0; i < 3; ++i) {
    t = Intersect(t, Slab(o[i], d[i], center[i] - half[i], center[i] + half[i]));
    if (t.empty()) return kNoInterval;
  }
  return t;
}

// |o + t d - c|² = r². The discriminant is a (r² - |l|²) with l the offset
// of the closest point of the line from the centre (Haines et al., "Precise
// ray/sphere intersection", Ray Tracing Gems ch. 7): b² - a c would cancel
// for a small sphere far away.
Interval RaySphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d, const Eigen::Vector3d& center,
                   double radius) {
  const Eigen::Vector3d oc = o - center;
  const double a = d.squaredNorm();
  const double b = d.dot(oc);
  const Eigen::Vector3d l = oc - (b / a) * d;
  return QuadraticInside(a, b, oc.squaredNorm() - radius * radius,
                         a * (radius - l.norm()) * (radius + l.norm()));
}

// Infinite cylinder about W z, clipped by the caps z = c_z ± half_height; the
// radial quadratic is the sphere's in the xy plane.
Interval RayCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     const Eigen::Vector3d& center, double radius, double half_height) {
  const Eigen::Vector2d oc(o.x() - center.x(), o.y() - center.y());
  const Eigen::Vector2d dxy(d.x(), d.y());
  const double a = dxy.squaredNorm();
  const double c = oc.squaredNorm() - radius * radius;
  Interval radial;
  if (a < std::numeric_limits<double>::min()) {
    // Parallel to the axis: inside for all t or for none.
    if (c > 0.0) return kNoInterval;
  } else {
    const double b = dxy.dot(oc);
    const double l = (oc - (b / a) * dxy).norm();
    radial = QuadraticInside(a, b, c, a * (radius - l) * (radius + l));
    if (radial.empty()) return kNoInterval;
  }
  return Intersect(radial,
                   Slab(o.z(), d.z(), center.z() - half_height, center.z() + half_height));
}

// The shape shrunk by `inset` m on every side (the core of a falloff band;
// inset = 0 is the shape itself).
Interval RayShape(const MediumState::Live& v, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                  double inset) {
  switch (v.shape) {
    case VolumeShape::kBox:
      return RayBox(o, d, v.center_W, v.half_extents_m.array() - inset);
    case VolumeShape::kSphere:
      return RaySphere(o, d, v.center_W, v.radius_m - inset);
    case VolumeShape::kCylinder:
      return RayCylinder(o, d, v.center_W, v.radius_m - inset, v.half_height_m - inset);
    case VolumeShape::kEverywhere:
      break;
  }
  return Interval{};
}

// Distance from p to the nearest boundary surface, m; <= 0 outside.
double DepthInside(const MediumState::Live& v, const Eigen::Vector3d& p) {
  const Eigen::Vector3d q = p - v.center_W;
  switch (v.shape) {
    case VolumeShape::kBox:
      return (v.half_extents_m - q.cwiseAbs()).minCoeff();
    case VolumeShape::kSphere:
      return v.radius_m - q.norm();
    case VolumeShape::kCylinder:
      return std::min(v.radius_m - q.head<2>().norm(), v.half_height_m - std::abs(q.z()));
    case VolumeShape::kEverywhere:
      break;
  }
  return kInfinity;
}

// Density in [0, 1] at p: min(1, depth / falloff) inside, 0 outside.
double Density(const MediumState::Live& v, const Eigen::Vector3d& p) {
  const double depth = DepthInside(v, p);
  if (!(depth > 0.0)) return 0.0;
  if (v.falloff_m <= 0.0 || depth >= v.falloff_m) return 1.0;
  return depth / v.falloff_m;
}

// α of the volume at the wavelength, 1/m. Kim's q belongs to the volume (it
// is fixed by the full-density visibility), so α at every wavelength scales
// with the density; the LiDAR's wavelength is precomputed.
double VolumeAlpha(const MediumState::Live& v, double wavelength_nm) {
  if (wavelength_nm == kLidarWavelengthNm) return v.alpha_lidar;
  if (wavelength_nm == kVisibleWavelengthNm || v.kim_q == 0.0) return v.alpha_550;
  return v.alpha_550 * std::pow(wavelength_nm / kVisibleWavelengthNm, -v.kim_q);
}

// Calls sink(s0, s1, alpha) for each piece of [0, length] along the ray where
// the volume has α > 0, in order: the falloff band on the way in (steps of at
// most falloff / 8, α at each midpoint), the core at full α, the band out.
template <typename Sink>
void ForEachPiece(const MediumState::Live& v, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                  double length_m, double alpha, Sink&& sink) {
  const Interval ray{0.0, length_m};
  const Interval chord = Intersect(RayShape(v, o, d, 0.0), ray);
  if (chord.empty()) return;
  if (v.falloff_m <= 0.0 || v.shape == VolumeShape::kEverywhere) {
    sink(chord.t0, chord.t1, alpha);
    return;
  }
  const double max_step = v.falloff_m / kFalloffSteps;
  const auto band = [&](double a, double b) {
    if (!(b > a)) return;
    const double steps = std::ceil((b - a) / max_step);
    const double step = (b - a) / steps;
    const int n = static_cast<int>(steps);
    for (int k = 0; k < n; ++k) {
      const double s0 = a + k * step;
      const double s1 = (k + 1 == n) ? b : a + (k + 1) * step;
      const double alpha_mid = alpha * Density(v, o + (0.5 * (s0 + s1)) * d);
      if (alpha_mid > 0.0) sink(s0, s1, alpha_mid);
    }
  };
  const Interval core = Intersect(RayShape(v, o, d, v.falloff_m), chord);
  if (core.empty()) {
    band(chord.t0, chord.t1);
    return;
  }
  band(chord.t0, core.t0);
  sink(core.t0, core.t1, alpha);
  band(core.t1, chord.t1);
}

// A breakpoint of one piece in the merge of overlapping volumes.
struct Breakpoint {
  double s;      // m along the ray
  double alpha;  // 1/m added (start) or removed (end)
  int step;      // +1 start, -1 end
};

}  // namespace

// ------------------------------------------------------------ public functions

double VisibilityFromAlpha(double alpha_550_per_m) {
  return alpha_550_per_m > 0.0 ? kLn20 / alpha_550_per_m : kInfinity;
}

double AlphaFromVisibility(double visibility_m) { return kLn20 / visibility_m; }

double AlphaAtWavelength(double alpha_550_per_m, double wavelength_nm, MediumKind kind) {
  if (kind == MediumKind::kDust || !(alpha_550_per_m > 0.0)) return alpha_550_per_m;
  const double q = KimExponent(VisibilityFromAlpha(alpha_550_per_m) * 1e-3);
  return alpha_550_per_m * std::pow(wavelength_nm / kVisibleWavelengthNm, -q);
}

void MediumVolume::Validate() const {
  CheckNonNegative(*this, "alpha_550_per_m", alpha_550_per_m);
  CheckFiniteVector(*this, "center_W", center_W);
  CheckFiniteVector(*this, "wind_mps_W", wind_mps_W);
  switch (shape) {
    case VolumeShape::kBox:
      CheckPositive(*this, "half_extents_m.x", half_extents_m.x());
      CheckPositive(*this, "half_extents_m.y", half_extents_m.y());
      CheckPositive(*this, "half_extents_m.z", half_extents_m.z());
      break;
    case VolumeShape::kSphere:
      CheckPositive(*this, "radius_m", radius_m);
      break;
    case VolumeShape::kCylinder:
      CheckPositive(*this, "radius_m", radius_m);
      CheckPositive(*this, "half_height_m", half_height_m);
      break;
    case VolumeShape::kEverywhere:
      break;
  }
  CheckNonNegative(*this, "falloff_m", falloff_m);
  const double smallest = SmallestHalfSize(*this);
  if (falloff_m > smallest) {
    Reject(*this, "falloff_m", FormatValue(falloff_m),
           "must be <= the smallest half-size of the volume (" + FormatValue(smallest) + " m)");
  }
  if (to <= from) {
    Reject(*this, "to", std::to_string(to),
           "must be > from (" + std::to_string(from) + " ns)");
  }
  CheckNonNegative(*this, "ramp_in_s", ramp_in_s);
  CheckNonNegative(*this, "ramp_out_s", ramp_out_s);
  const double duration_s = ToSeconds(to - from);
  if (ramp_in_s + ramp_out_s > duration_s) {
    Reject(*this, "ramp_in_s + ramp_out_s", FormatValue(ramp_in_s + ramp_out_s),
           "must be <= to - from (" + FormatValue(duration_s) + " s)");
  }
}

// ------------------------------------------------------------ MediumState

bool MediumState::empty() const { return live_.empty(); }

double MediumState::OpticalDepth(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                                 double length_m, double wavelength_nm) const {
  if (live_.empty() || !(length_m > 0.0)) return 0.0;
  // Σ α (s1 - s0) over every volume's pieces: the pieces Segments merges.
  double depth = 0.0;
  for (const Live& v : live_) {
    ForEachPiece(v, origin_W, dir_W, length_m, VolumeAlpha(v, wavelength_nm),
                 [&depth](double s0, double s1, double alpha) { depth += alpha * (s1 - s0); });
  }
  return depth;
}

void MediumState::Segments(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                           double length_m, double wavelength_nm,
                           std::vector<AlphaSegment>& out) const {
  out.clear();
  if (live_.empty() || !(length_m > 0.0)) return;
  const auto append = [&out](double s0, double s1, double alpha) {
    out.push_back(AlphaSegment{s0, s1, alpha});
  };
  int volumes_hit = 0;
  for (const Live& v : live_) {
    const std::size_t before = out.size();
    ForEachPiece(v, origin_W, dir_W, length_m, VolumeAlpha(v, wavelength_nm), append);
    if (out.size() > before) ++volumes_hit;
  }
  // One volume's pieces are already ordered and disjoint.
  if (volumes_hit <= 1) return;

  // Overlapping volumes: sweep the sorted breakpoints of all pieces, summing
  // the α of the pieces open between consecutive breakpoints. The scratch
  // buffer is per thread so steady-state queries do not allocate.
  thread_local std::vector<Breakpoint> breakpoints;
  breakpoints.clear();
  for (const AlphaSegment& piece : out) {
    breakpoints.push_back({piece.s0, piece.alpha, +1});
    breakpoints.push_back({piece.s1, piece.alpha, -1});
  }
  std::sort(breakpoints.begin(), breakpoints.end(),
            [](const Breakpoint& a, const Breakpoint& b) { return a.s < b.s; });
  out.clear();
  double alpha = 0.0;
  int open = 0;
  double previous_s = breakpoints.front().s;
  for (const Breakpoint& b : breakpoints) {
    if (open > 0 && b.s > previous_s && alpha > 0.0) {
      if (!out.empty() && out.back().s1 == previous_s && out.back().alpha == alpha) {
        out.back().s1 = b.s;  // same α continues
      } else {
        out.push_back(AlphaSegment{previous_s, b.s, alpha});
      }
    }
    alpha += b.step * b.alpha;
    open += b.step;
    if (open == 0) alpha = 0.0;  // no rounding residue between volumes
    previous_s = b.s;
  }
}

bool MediumState::MayReach(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W) const {
  for (const Live& v : live_) {
    Eigen::Vector3d half = Eigen::Vector3d::Constant(kInfinity);  // reaches all, unless known
    switch (v.shape) {
      case VolumeShape::kBox:
        half = v.half_extents_m;
        break;
      case VolumeShape::kSphere:
        half.setConstant(v.radius_m);
        break;
      case VolumeShape::kCylinder:
        half = {v.radius_m, v.radius_m, v.half_height_m};
        break;
      case VolumeShape::kEverywhere:
        return true;
    }
    if (((v.center_W - half).array() <= hi_W.array()).all() &&
        ((v.center_W + half).array() >= lo_W.array()).all()) {
      return true;
    }
  }
  return false;
}

double MediumState::AlphaAt(const Eigen::Vector3d& p_W, double wavelength_nm) const {
  double alpha = 0.0;
  for (const Live& v : live_) {
    const double density = Density(v, p_W);
    if (density > 0.0) alpha += density * VolumeAlpha(v, wavelength_nm);
  }
  return alpha;
}

// ------------------------------------------------------------ Medium

Medium::Medium(std::vector<MediumVolume> volumes) : volumes_(std::move(volumes)) {
  for (const MediumVolume& v : volumes_) v.Validate();
}

MediumState Medium::At(Timestamp t) const {
  MediumState state;
  for (const MediumVolume& v : volumes_) {
    if (t < v.from || t >= v.to) continue;
    const double alpha_550 = v.alpha_550_per_m * DensityScale(v, t);
    if (!(alpha_550 > 0.0)) continue;
    const double kim_q =
        v.kind == MediumKind::kDust ? 0.0 : KimExponent(VisibilityFromAlpha(v.alpha_550_per_m) * 1e-3);
    MediumState::Live live;
    live.kind = v.kind;
    live.shape = v.shape;
    live.center_W = v.center_W + v.wind_mps_W * ToSeconds(t - v.from);
    live.half_extents_m = v.half_extents_m;
    live.radius_m = v.radius_m;
    live.half_height_m = v.half_height_m;
    live.alpha_550 = alpha_550;
    live.kim_q = kim_q;
    live.alpha_lidar = alpha_550 * std::pow(kLidarWavelengthNm / kVisibleWavelengthNm, -kim_q);
    live.falloff_m = v.shape == VolumeShape::kEverywhere ? 0.0 : v.falloff_m;
    state.live_.push_back(live);
  }
  return state;
}

}  // namespace gauntlet::sensors
