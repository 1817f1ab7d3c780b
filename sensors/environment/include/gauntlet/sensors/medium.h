// The participating medium shared by every sensor (DESIGN §3): smoke, fog and
// dust volumes with an extinction coefficient α(x, t) in 1/m. The LiDAR and
// the camera ask the same questions of it along their rays: the optical depth
// ∫α ds of a segment, and the piecewise-constant α along it. Visibility is
// the meteorological optical range MOR = ln 20 / α at 550 nm everywhere.
//
// Usage: a Medium holds the volumes of a run with their time profiles; At(t)
// freezes them at one instant into a MediumState, which answers ray queries
// cheaply (a sensor takes one state per block of rays or per frame).
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/time.h"

namespace gauntlet::sensors {

// What a volume is made of; decides how α scales with wavelength.
enum class MediumKind {
  kSmoke,  // α(λ) by Kim's exponent of the 550 nm visibility (as fog)
  kFog,    // α(λ) by Kim's exponent
  kDust,   // large particles: α independent of λ (q = 0)
};

enum class VolumeShape {
  kBox,         // centre, half_extents_m (axis-aligned in W)
  kSphere,      // centre, radius_m
  kCylinder,    // centre, radius_m, half_height_m (axis along W z)
  kEverywhere,  // fills all space (homogeneous fog)
};

// One volume of the medium and its time profile.
struct MediumVolume {
  std::string name;  // e.g. the degradation event's name
  MediumKind kind = MediumKind::kSmoke;
  VolumeShape shape = VolumeShape::kBox;
  Eigen::Vector3d center_W = Eigen::Vector3d::Zero();        // m, at from
  Eigen::Vector3d half_extents_m = Eigen::Vector3d::Ones();  // m, kBox
  double radius_m = 1.0;                                     // m, kSphere / kCylinder
  double half_height_m = 1.0;                                // m, kCylinder
  double alpha_550_per_m = 0.0;  // 1/m, extinction at 550 nm at full density, >= 0
  // Density rises linearly from 0 at the boundary to 1 at falloff_m inside
  // (distance to the nearest boundary surface); 0 = a sharp edge.
  double falloff_m = 0.0;
  Timestamp from = 0;       // ns: the volume exists in [from, to)
  Timestamp to = 0;         // ns
  double ramp_in_s = 0.0;   // s: density rises linearly from 0 at `from`
  double ramp_out_s = 0.0;  // s: and falls linearly to 0 at `to`
  // The volume drifts with the wind: centre(t) = center_W + wind (t - from).
  Eigen::Vector3d wind_mps_W = Eigen::Vector3d::Zero();  // m/s

  // Throws InputError naming the field and rule when a value is invalid.
  void Validate() const;
};

// One piece of a ray with constant α: s in [s0, s1), m along the ray.
struct AlphaSegment {
  double s0 = 0.0;     // m
  double s1 = 0.0;     // m
  double alpha = 0.0;  // 1/m at the query's wavelength, > 0
};

// Wavelengths the sensors use, nm.
inline constexpr double kVisibleWavelengthNm = 550.0;
inline constexpr double kLidarWavelengthNm = 905.0;

// MOR = ln 20 / α_550 (5 % contrast), m. Infinite for α = 0.
double VisibilityFromAlpha(double alpha_550_per_m);
// α_550 = ln 20 / MOR, 1/m.
double AlphaFromVisibility(double visibility_m);
// Extinction at wavelength λ from the 550 nm value (DESIGN §3):
// α(λ) = α_550 (λ / 550 nm)^(-q), q by Kim from V = MOR in km: 1.6 for
// V > 50, 1.3 for 6 < V <= 50, 0.16 V + 0.34 for 1 < V <= 6, V - 0.5 for
// 0.5 < V <= 1, 0 below; q = 0 for dust.
// Inside a MediumState a volume keeps the q of its full-density α_550 (its
// particles do not change as it thins), so α at every wavelength scales with
// the volume's density: a falloff edge or a time ramp thins both alike.
double AlphaAtWavelength(double alpha_550_per_m, double wavelength_nm, MediumKind kind);

// The medium frozen at one instant: each live volume with its centre and
// density scale at that time. Cheap to copy; thread-safe to query.
class MediumState {
 public:
  MediumState() = default;

  // True when no volume has α > 0 at this instant.
  bool empty() const;

  // ∫ α ds over s in [0, length] along origin + s dir (dir unit), 1/m · m.
  double OpticalDepth(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W,
                      double length_m, double wavelength_nm) const;

  // The pieces of [0, length] along the ray where α > 0, ordered by s, not
  // overlapping (overlapping volumes add their α). A falloff edge is split
  // into steps of at most falloff_m / 8, each with the α at its midpoint, so
  // the sum of α (s1 - s0) over the pieces equals OpticalDepth. Clears `out`
  // first; reusing one vector across rays avoids allocation in hot loops.
  void Segments(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& dir_W, double length_m,
                double wavelength_nm, std::vector<AlphaSegment>& out) const;

  // α at a point, 1/m at the wavelength.
  double AlphaAt(const Eigen::Vector3d& p_W, double wavelength_nm) const;

  // False when no volume can have α > 0 inside the axis-aligned box
  // [lo, hi] (each volume's own bounding box misses it), so every ray
  // segment within the box has no Segments: a cheap test for a bundle of
  // rays. True is only a maybe.
  bool MayReach(const Eigen::Vector3d& lo_W, const Eigen::Vector3d& hi_W) const;

  // One volume as Medium::At froze it (public only so medium.cpp's helpers
  // can name it; a MediumState's volumes are not reachable from outside).
  struct Live {
    MediumKind kind = MediumKind::kSmoke;
    VolumeShape shape = VolumeShape::kBox;
    Eigen::Vector3d center_W = Eigen::Vector3d::Zero();  // m, after the wind drift
    Eigen::Vector3d half_extents_m = Eigen::Vector3d::Ones();
    double radius_m = 1.0;
    double half_height_m = 1.0;
    double alpha_550 = 0.0;    // 1/m at this instant: full α_550 × time profile
    double kim_q = 0.0;        // Kim's exponent of the full-density visibility
    double alpha_lidar = 0.0;  // 1/m at kLidarWavelengthNm: alpha_550 (905/550)^(-kim_q)
    double falloff_m = 0.0;    // m; 0 for kEverywhere
  };

 private:
  friend class Medium;
  std::vector<Live> live_;
};

class Medium {
 public:
  Medium() = default;
  // Validates every volume (InputError naming the volume and field).
  explicit Medium(std::vector<MediumVolume> volumes);

  const std::vector<MediumVolume>& volumes() const { return volumes_; }
  bool empty() const { return volumes_.empty(); }

  // The volumes alive at t with their profile applied (ramps, wind drift).
  MediumState At(Timestamp t) const;

 private:
  std::vector<MediumVolume> volumes_;
};

}  // namespace gauntlet::sensors
