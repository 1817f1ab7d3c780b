#include "gauntlet/sensors/lidar.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <span>

#include <mujoco/mujoco.h>
#include <tbb/blocked_range.h>
#include <tbb/enumerable_thread_specific.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include "gauntlet/core/error.h"
#include "gauntlet/core/rng.h"
#include "gauntlet/sim/mjcf_model.h"
#include "medium_return.h"
#include "ray_scene.h"

namespace gauntlet::sensors {
namespace {

using lidar_internal::kPacketRays;
using lidar_internal::MediumReturnModel;
using lidar_internal::RayPacket;
using lidar_internal::RayScene;

constexpr double kDegToRad = std::numbers::pi / 180.0;
constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// Rays are processed in fixed blocks (never split by thread count, so the
// medium's instant and every draw are the same for any number of threads).
constexpr int kBlockRays = 256;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// What a packet out of every volume's reach is shaded in.
const MediumState kClearAir;
static_assert(kBlockRays % kPacketRays == 0, "a block is whole packets");
// Up to two returns per ray (dual mode).
constexpr int kMaxReturns = 2;
// Embree's limit on motion-blur time steps.
constexpr int kMaxMotionSteps = 129;

// Rosette prism frequencies, Hz: an irrational ratio (the golden ratio)
// keeps the pattern from repeating.
constexpr double kRosetteF1Hz = 73.0;
constexpr double kRosetteF2Hz = kRosetteF1Hz * 0.6180339887498949;

// Reflectivity of a material name: the longest '_'-separated suffix in the
// table (office_wood_floor -> wood_floor -> floor), else the default.
double ReflectivityOf(const std::string& material, const LidarConfig& config) {
  for (std::size_t start = 0; start != std::string::npos;) {
    const auto found = config.reflectivity.find(material.substr(start));
    if (found != config.reflectivity.end()) return found->second;
    const std::size_t underscore = material.find('_', start);
    start = underscore == std::string::npos ? std::string::npos : underscore + 1;
  }
  return config.default_reflectivity;
}

// Azimuth and elevation of a unit direction in S, degrees.
void AzEl(const Eigen::Vector3d& d, double* az_deg, double* el_deg) {
  *az_deg = std::atan2(d.y(), d.x()) * kRadToDeg;
  *el_deg = std::asin(std::clamp(d.z(), -1.0, 1.0)) * kRadToDeg;
}

// One ray of the pattern, in the sensor frame.
struct PatternRay {
  Eigen::Vector3d d_S;
  double t_s;       // fire time from the scan start, s
  Timestamp t_ns;   // the same, ns
  float time;       // the same over the scan period, in [0, 1] (motion blur)
  std::uint16_t ring;
  float az_deg, el_deg;
};

// A candidate return of one ray.
struct Return {
  double range_m = 0.0;    // measured, with range noise
  double intensity = 0.0;  // measured, before quantisation
  ReturnLabel label = ReturnLabel::kHardTarget;
  double true_range_m = 0.0;  // without range noise (the point's truth)
};

// What one ray produced: up to two returns, in output order.
struct RayResult {
  Return returns[kMaxReturns];
  int count = 0;
  bool crossed = false;  // its path crosses a medium volume
};

// One ray as cast: its origin (W, m) and direction (W, as traced, float),
// and where it ended.
struct CastRay {
  Eigen::Vector3d origin_W;
  float dir[3];
  float distance;  // m; +inf on a miss
  int geom;        // MuJoCo geom id; -1 on a miss
  float normal[3];
};

}  // namespace

bool LidarSector::Contains(double az_deg, double el_deg) const {
  if (el_deg < el_from_deg || el_deg > el_to_deg) return false;
  if (az_from_deg <= -180.0 && az_to_deg >= 180.0) return true;
  // Counter-clockwise span from az_from to az_to, wrapping at ±180°.
  const auto wrap = [](double a) { return a - 360.0 * std::floor(a / 360.0); };  // [0, 360)
  const double span = wrap(az_to_deg - az_from_deg);
  return wrap(az_deg - az_from_deg) <= (span == 0.0 ? 360.0 : span);
}

LidarOcclusionSchedule::LidarOcclusionSchedule(LidarOcclusion always)
    : entries{{std::numeric_limits<Timestamp>::min(), std::numeric_limits<Timestamp>::max(), std::move(always)}} {}

LidarOcclusion LidarOcclusionSchedule::At(Timestamp t) const {
  if (entries.size() == 1 && t >= entries[0].from && t < entries[0].to) return entries[0].occlusion;
  LidarOcclusion out;
  double kept = 1.0;  // probability a ray survives every entry's dropouts
  for (const Entry& e : entries) {
    if (t < e.from || t >= e.to) continue;
    out.covers.insert(out.covers.end(), e.occlusion.covers.begin(), e.occlusion.covers.end());
    out.dirt.insert(out.dirt.end(), e.occlusion.dirt.begin(), e.occlusion.dirt.end());
    kept *= 1.0 - e.occlusion.dropout_probability;
  }
  out.dropout_probability = 1.0 - kept;
  return out;
}

struct Lidar::Impl {
  LidarConfig config;
  Pose X_BS;
  std::uint64_t seed = 0;
  Timestamp period = 0;
  sim::MjModelPtr model;
  std::unique_ptr<RayScene> scene;
  std::vector<std::string> moving_names;
  std::vector<float> geom_reflectivity;  // by MuJoCo geom id
  std::vector<PatternRay> pattern;       // spinning: fixed; rosette: per scan
  MediumReturnModel medium_model;
  // Per (ray, return): one pair of normal deviates, the range noise and the
  // receiver noise of that return.
  CounterRandom dropout, return_noise;
  double medium_sigma_m = 0.0;  // range noise of a medium return, 1σ: range and jitter in quadrature
  bool noisy = false;           // any of the range, receiver and medium noises is on
  std::unique_ptr<tbb::task_arena> arena;
  // The scan under way, reused across scans: each block's points and labels
  // packed from the start of its own slice of kBlockRays * kMaxReturns, and
  // its counts.
  std::vector<LidarPoint> block_points;
  std::vector<ReturnLabel> block_labels;
  std::vector<PointTruth> block_truth;
  std::vector<LidarScanStats> block_stats;
  // Per-thread buffers of one block, reused across blocks and scans.
  struct Scratch {
    RayPacket packet;
    std::vector<AlphaSegment> segments;
    double noise_first[2 * kBlockRays], noise_second[2 * kBlockRays];  // the block's noise pairs
  };
  tbb::enumerable_thread_specific<Scratch> scratch;

  Impl(const LidarConfig& c, std::uint64_t s)
      : config(c),
        seed(s),
        dropout(s, c.name, "dropout"),
        return_noise(s, c.name, "return_noise"),
        medium_sigma_m(std::hypot(c.range_noise_m, c.medium_range_jitter_m)),
        noisy(!(c.range_noise_m == 0.0 && c.receiver_noise == 0.0 && c.medium_range_jitter_m == 0.0)) {}

  void BuildSpinningPattern();
  void BuildRosettePattern(Timestamp t_start);
  Pose SensorPoseAt(const std::vector<LidarMotionSample>& motion, Timestamp t,
                    std::size_t* hint) const;
  void SetMotion(const std::vector<LidarMotionSample>& motion, Timestamp t_start);
  // return_noise's pairs first_counter + stride·j, j < count, into first
  // and second (all 0 when the sensor has no noise). Ray id's hard (or
  // cover) return draws pair 2 id, its medium return pair 2 id + 1.
  void Noise(std::uint64_t first_counter, std::uint64_t stride, int count, double* first,
             double* second) const;
  // `hard_noise` and `medium_noise` are the ray's two noise pairs.
  RayResult Shade(std::int64_t ray_id, const PatternRay& ray, const CastRay& cast,
                  const MediumState& medium, const LidarOcclusion& occlusion,
                  std::vector<AlphaSegment>& segments, const CounterRandom::Pair& hard_noise,
                  const CounterRandom::Pair& medium_noise) const;
  // Casts and shades block `block` of scan `index` (rays block * kBlockRays
  // on, in packets built in place) into its slice of block_points and
  // block_labels and its block_stats.
  void CastBlock(std::int64_t index, int block, Timestamp t_start,
                 const std::vector<LidarMotionSample>& motion, const Medium& medium,
                 const LidarOcclusionSchedule& occlusion, Scratch& buffers);
};

void Lidar::Impl::BuildSpinningPattern() {
  const int beams = static_cast<int>(config.elevations_deg.size());
  const double column_s = 1.0 / (config.rate_hz * config.columns);
  pattern.resize(static_cast<std::size_t>(beams) * static_cast<std::size_t>(config.columns));
  std::size_t i = 0;
  for (int c = 0; c < config.columns; ++c) {
    // Clockwise seen from above, starting at the rear.
    const double az = (180.0 - 360.0 * c / config.columns) * kDegToRad;
    for (int b = 0; b < beams; ++b) {
      const double el = config.elevations_deg[static_cast<std::size_t>(b)] * kDegToRad;
      PatternRay& r = pattern[i++];
      r.d_S = {std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el)};
      r.t_s = c * column_s + b * config.beam_fire_interval_s;
      r.t_ns = static_cast<Timestamp>(std::llround(r.t_s * 1e9));
      r.time = static_cast<float>(std::clamp(r.t_s * config.rate_hz, 0.0, 1.0));
      r.ring = static_cast<std::uint16_t>(b);
      double az_deg = 0.0, el_deg = 0.0;
      AzEl(r.d_S, &az_deg, &el_deg);
      r.az_deg = static_cast<float>(az_deg);
      r.el_deg = static_cast<float>(el_deg);
    }
  }
}

// The rosette of two counter-rotating prisms: the beam's offset from the
// optical axis is the sum of two unit phasors, p = (e^{iφ1} + e^{-iφ2}) / 2
// (|p| <= 1), scaled to the half field of view. The phases run on absolute
// time, so consecutive scans fill different parts of the field.
void Lidar::Impl::BuildRosettePattern(Timestamp t_start) {
  const int n = config.RaysPerScan();
  pattern.resize(static_cast<std::size_t>(n));
  const double half_fov = 0.5 * config.rosette_fov_deg * kDegToRad;
  for (int j = 0; j < n; ++j) {
    const double t_s = j / config.rosette_points_per_s;
    const double t_abs = ToSeconds(t_start) + t_s;
    const double phi1 = 2.0 * std::numbers::pi * std::fmod(kRosetteF1Hz * t_abs, 1.0);
    const double phi2 = 2.0 * std::numbers::pi * std::fmod(kRosetteF2Hz * t_abs, 1.0);
    const double px = 0.5 * (std::cos(phi1) + std::cos(phi2));
    const double py = 0.5 * (std::sin(phi1) - std::sin(phi2));
    const double off_axis = half_fov * std::hypot(px, py);
    const double around = std::atan2(py, px);
    PatternRay& r = pattern[static_cast<std::size_t>(j)];
    r.d_S = {std::cos(off_axis), std::sin(off_axis) * std::cos(around),
             std::sin(off_axis) * std::sin(around)};
    r.t_s = t_s;
    r.t_ns = static_cast<Timestamp>(std::llround(t_s * 1e9));
    r.time = static_cast<float>(std::clamp(t_s * config.rate_hz, 0.0, 1.0));
    r.ring = 0;
    double az_deg = 0.0, el_deg = 0.0;
    AzEl(r.d_S, &az_deg, &el_deg);
    r.az_deg = static_cast<float>(az_deg);
    r.el_deg = static_cast<float>(el_deg);
  }
}

// The sensor pose at t, interpolated between the physics samples around it.
// `hint` is the index of the sample interval last used (times only grow
// within a block).
Pose Lidar::Impl::SensorPoseAt(const std::vector<LidarMotionSample>& motion, Timestamp t,
                               std::size_t* hint) const {
  std::size_t k = std::min(*hint, motion.size() - 1);
  while (k > 0 && motion[k].t > t) --k;
  while (k + 1 < motion.size() && motion[k + 1].t <= t) ++k;
  *hint = k;
  if (k + 1 >= motion.size() || motion[k].t == t) return motion[k].X_WB * X_BS;
  const double u = static_cast<double>(t - motion[k].t) / static_cast<double>(motion[k + 1].t - motion[k].t);
  return Interpolate(motion[k].X_WB, motion[k + 1].X_WB, u) * X_BS;
}

// The moving bodies' poses at K uniform instants over the scan (Embree's
// motion blur interpolates between them by each ray's normalised time).
void Lidar::Impl::SetMotion(const std::vector<LidarMotionSample>& motion, Timestamp t_start) {
  if (moving_names.empty()) return;
  const std::size_t samples_in_scan = static_cast<std::size_t>(std::count_if(
      motion.begin(), motion.end(),
      [&](const LidarMotionSample& m) { return m.t >= t_start && m.t <= t_start + period; }));
  const int steps = static_cast<int>(std::clamp<std::size_t>(samples_in_scan, 2, kMaxMotionSteps));
  std::vector<std::vector<Pose>> poses(static_cast<std::size_t>(steps));
  std::size_t k = 0;
  for (int s = 0; s < steps; ++s) {
    const Timestamp t = t_start + period * s / (steps - 1);
    while (k + 1 < motion.size() && motion[k + 1].t <= t) ++k;
    auto& at = poses[static_cast<std::size_t>(s)];
    at.resize(moving_names.size());
    for (std::size_t b = 0; b < moving_names.size(); ++b) {
      if (k + 1 >= motion.size() || motion[k].t == t) {
        at[b] = motion[k].X_W_moving[b];
      } else {
        const double u = static_cast<double>(t - motion[k].t) /
                         static_cast<double>(motion[k + 1].t - motion[k].t);
        at[b] = Interpolate(motion[k].X_W_moving[b], motion[k + 1].X_W_moving[b], u);
      }
    }
  }
  scene->SetMotion(poses);
}

void Lidar::Impl::Noise(std::uint64_t first_counter, std::uint64_t stride, int count, double* first,
                        double* second) const {
  if (noisy) {
    return_noise.NormalPairs(first_counter, stride, static_cast<std::size_t>(count), first, second);
  } else {
    std::fill_n(first, count, 0.0);
    std::fill_n(second, count, 0.0);
  }
}

// The returns of one ray (DESIGN §3): sensor cover, dropout, hard target
// with two-way transmittance and dirt, the medium's soft return (Hahner et
// al. 2021), receiver noise against the detection threshold, range noise,
// and the return mode.
RayResult Lidar::Impl::Shade(std::int64_t ray_id, const PatternRay& ray, const CastRay& hit,
                             const MediumState& medium, const LidarOcclusion& occlusion,
                             std::vector<AlphaSegment>& segments, const CounterRandom::Pair& hard_noise,
                             const CounterRandom::Pair& medium_noise) const {
  RayResult out;
  const auto id = static_cast<std::uint64_t>(ray_id);
  const double p_drop = 1.0 - (1.0 - config.dropout_probability) * (1.0 - occlusion.dropout_probability);
  if (p_drop > 0.0 && dropout.Uniform(id) < p_drop) return out;

  // A return whose measured range (with its noise) falls below the minimum
  // range is not reported, as a driver drops it; this also keeps a noisy
  // near return from landing behind the sensor. The maximum range bounds
  // the true distance (a detection limit), as the ray cast does.
  const auto in_range = [&](double measured_m) { return measured_m >= config.min_range_m; };
  double window = 1.0;  // two-way transmission of dirt on the window
  for (const auto& dirt : occlusion.dirt) {
    if (dirt.sector.Contains(ray.az_deg, ray.el_deg)) window *= dirt.transmission * dirt.transmission;
  }
  // The medium's α segments along the ray out to `range_m` (into
  // `segments`) and their two-way transmittance exp(-2 ∫α).
  const auto two_way_transmittance = [&](double range_m) {
    if (medium.empty()) return 1.0;
    const Eigen::Vector3d dir(hit.dir[0], hit.dir[1], hit.dir[2]);
    medium.Segments(hit.origin_W, dir, range_m, kLidarWavelengthNm, segments);
    out.crossed = !segments.empty();
    double tau = 0.0;
    for (const auto& seg : segments) tau += seg.alpha * (seg.s1 - seg.s0);
    return std::exp(-2.0 * tau);
  };
  // A cover over the aperture ends the ray at the cover unless a target
  // lies nearer. Its return is shaded as a target facing the sensor: the
  // window's dirt and the medium in front of it attenuate it, and it must
  // reach the detection threshold and lie within range (a cover nearer than
  // the minimum range blocks the ray and gives nothing).
  const LidarOcclusion::Cover* nearest = nullptr;
  for (const auto& c : occlusion.covers) {
    if (c.sector.Contains(ray.az_deg, ray.el_deg) && (nearest == nullptr || c.range_m < nearest->range_m)) {
      nearest = &c;
    }
  }
  if (nearest != nullptr && !(std::isfinite(hit.distance) && hit.distance < nearest->range_m)) {
    const LidarOcclusion::Cover& cover = *nearest;
    const double transmittance = two_way_transmittance(cover.range_m);
    const CounterRandom::Pair& n = hard_noise;
    const double i =
        config.intensity_scale * cover.reflectivity / (cover.range_m * cover.range_m) * transmittance * window;
    const Return ret{cover.range_m + config.range_noise_m * n.first, i + config.receiver_noise * n.second,
                     ReturnLabel::kSensorCover, cover.range_m};
    if (cover.range_m >= config.min_range_m && i > 0.0 && ret.intensity >= config.detection_threshold &&
        in_range(ret.range_m)) {
      out.returns[0] = ret;
      out.count = 1;
    }
    return out;
  }

  const bool has_target = std::isfinite(hit.distance) && hit.distance <= config.max_range_m;
  const double target_range = has_target ? hit.distance : config.max_range_m;
  const double transmittance = two_way_transmittance(target_range);

  // Candidates, measured with receiver noise (P_d = Φ((i - th) / σ)).
  Return hard_return, soft_return;
  bool hard_ok = false, soft_ok = false;
  if (has_target && hit.distance >= config.min_range_m) {
    const double cos_theta = std::abs(hit.dir[0] * hit.normal[0] + hit.dir[1] * hit.normal[1] +
                                      hit.dir[2] * hit.normal[2]);
    const double rho = geom_reflectivity[static_cast<std::size_t>(hit.geom)];
    const double i = config.intensity_scale * rho * cos_theta / (hit.distance * hit.distance) *
                     transmittance * window;
    const CounterRandom::Pair& n = hard_noise;
    hard_return = {hit.distance + config.range_noise_m * n.first, i + config.receiver_noise * n.second,
                   ReturnLabel::kHardTarget, hit.distance};
    hard_ok = i > 0.0 && hard_return.intensity >= config.detection_threshold && in_range(hard_return.range_m);
  }
  if (!medium.empty() && !segments.empty()) {
    // The medium's return is integrated only where it can be seen: its noise
    // is drawn first (by the ray's counter, so the order is free), and an
    // upper bound on its strength decides whether it could be detected and,
    // in the strongest and last modes, whether it could be reported beside
    // the hard return. The points are the same as integrating every ray.
    const CounterRandom::Pair& n = medium_noise;
    const double noise = config.receiver_noise * n.second;
    const double most =
        config.intensity_scale * medium_model.StrengthBound(segments, target_range, transmittance) * window +
        noise;
    bool seen = most >= config.detection_threshold;
    if (seen && hard_ok) {
      seen = config.return_mode == ReturnMode::kDual ||
             (config.return_mode == ReturnMode::kStrongest && most > hard_return.intensity);
    }
    if (seen) {
      const lidar_internal::SoftReturn soft = medium_model.Evaluate(segments, target_range);
      if (soft.strength > 0.0 && soft.range_m >= config.min_range_m) {
        const double i = config.intensity_scale * soft.strength * window;
        soft_return = {soft.range_m + medium_sigma_m * n.first, i + noise, ReturnLabel::kMedium, soft.range_m};
        soft_ok = soft_return.intensity >= config.detection_threshold && in_range(soft_return.range_m);
      }
    }
  }
  if (!hard_ok && !soft_ok) return out;
  if (hard_ok != soft_ok) {
    out.returns[0] = hard_ok ? hard_return : soft_return;
    out.count = 1;
    return out;
  }
  const bool hard_stronger = hard_return.intensity >= soft_return.intensity;
  switch (config.return_mode) {
    case ReturnMode::kStrongest:
      out.returns[0] = hard_stronger ? hard_return : soft_return;
      out.count = 1;
      break;
    case ReturnMode::kLast:  // the hard target lies behind the medium's peak
      out.returns[0] = hard_return;
      out.count = 1;
      break;
    case ReturnMode::kDual:
      out.returns[0] = hard_stronger ? hard_return : soft_return;
      out.returns[1] = hard_stronger ? soft_return : hard_return;
      out.count = 2;
      break;
  }
  return out;
}

void Lidar::Impl::CastBlock(std::int64_t index, int block, Timestamp t_start,
                            const std::vector<LidarMotionSample>& motion, const Medium& medium,
                            const LidarOcclusionSchedule& occlusion, Scratch& buffers) {
  const int n = static_cast<int>(pattern.size());
  const int first = block * kBlockRays;
  const int count = std::min(kBlockRays, n - first);
  // The medium and the occlusion at the block's middle instant (a block of
  // a spinning scan spans < 1 ms).
  const PatternRay& mid = pattern[static_cast<std::size_t>(first + count / 2)];
  const MediumState state = medium.empty() ? MediumState() : medium.At(t_start + mid.t_ns);
  const LidarOcclusion blocked = occlusion.At(t_start + mid.t_ns);
  // In clear air with an open aperture and no dropouts a ray returns its
  // hard target or nothing, shaded inline below (the arithmetic of Shade
  // with a transmittance and window of 1): the whole block when no volume
  // is there, else each packet that no volume reaches.
  const bool open = blocked.covers.empty() && blocked.dirt.empty() && config.dropout_probability == 0.0 &&
                    blocked.dropout_probability == 0.0;
  const bool clear = state.empty() && open;

  const std::size_t slice = static_cast<std::size_t>(block) * kBlockRays * kMaxReturns;
  LidarPoint* points = block_points.data() + slice;
  ReturnLabel* labels = block_labels.data() + slice;
  PointTruth* truth = block_truth.data() + slice;
  // Counted in a local and stored once at the end (neighbouring blocks'
  // stats share cache lines; no gain was measurable either way).
  LidarScanStats stats;
  int written = 0;
  // `R_WS` and `normal_W` (the hit's, a hard target only; else null) give
  // the point's truth.
  const auto emit = [&](const PatternRay& ray, double range_m, double intensity, ReturnLabel label,
                        int k, float true_range_m, const Eigen::Matrix3f& R_WS, const float* normal_W) {
    LidarPoint& p = points[written];
    const Eigen::Vector3d xyz = range_m * ray.d_S;
    p.x = static_cast<float>(xyz.x());
    p.y = static_cast<float>(xyz.y());
    p.z = static_cast<float>(xyz.z());
    // Quantised to whole counts, 0-255 (round half up).
    p.intensity = static_cast<float>(static_cast<int>(std::clamp(intensity, 0.0, 255.0) + 0.5));
    p.t = static_cast<float>(ray.t_s);
    p.ring = ray.ring;
    p.return_index = static_cast<std::uint8_t>(k);
    labels[written] = label;
    PointTruth& truth_k = truth[written];
    truth_k.range_m = true_range_m;
    if (normal_W != nullptr) {  // R_WSᵀ n_W
      for (int a = 0; a < 3; ++a) {
        truth_k.normal_S[a] = R_WS(0, a) * normal_W[0] + R_WS(1, a) * normal_W[1] + R_WS(2, a) * normal_W[2];
      }
    } else {
      truth_k.normal_S[0] = truth_k.normal_S[1] = truth_k.normal_S[2] = 0.0f;
    }
    stats.intensity_sum += p.intensity;
    ++written;
  };

  // The block's noise first, all at once (eight pairs at a time where the
  // CPU has AVX-512): in clear air the hard returns' pairs (ray j's at j),
  // else the hard and the medium pairs (ray j's at 2 j and 2 j + 1). Rays
  // that miss draw too and leave them unused; that was still the faster.
  const auto block_counter = 2 * static_cast<std::uint64_t>(index * n + first);
  if (clear) {
    Noise(block_counter, 2, count, buffers.noise_first, buffers.noise_second);
  } else {
    Noise(block_counter, 1, 2 * count, buffers.noise_first, buffers.noise_second);
  }

  RayPacket& packet = buffers.packet;
  // The sensor's poses in the packet (one per distinct fire time: one for
  // a spinning sensor that fires a column at once), and each lane's.
  Eigen::Vector3d pose_origin_W[kPacketRays];  // for the medium
  Eigen::Matrix3f pose_R_WS[kPacketRays];      // for the truth normals
  int lane_pose[kPacketRays];
  const double* offset = scene->scene_offset();
  const float tfar = static_cast<float>(config.max_range_m);
  std::size_t hint = 0;
  Timestamp last_t = -1;
  Pose X_WS = Pose::Identity();
  float origin_L[3] = {0.0f, 0.0f, 0.0f};
  for (int base = 0; base < count; base += kPacketRays) {
    const int lanes = std::min(kPacketRays, count - base);
    const PatternRay* rays = &pattern[static_cast<std::size_t>(first + base)];
    int poses = 0;
    for (int j = 0; j < lanes; ++j) {
      const PatternRay& ray = rays[j];
      const Timestamp t = t_start + ray.t_ns;
      const bool moved = t != last_t;
      if (moved) {
        X_WS = SensorPoseAt(motion, t, &hint);
        last_t = t;
        for (int a = 0; a < 3; ++a) origin_L[a] = static_cast<float>(X_WS.translation()[a] - offset[a]);
      }
      if (moved || j == 0) {
        pose_origin_W[poses] = X_WS.translation();
        pose_R_WS[poses] = X_WS.linear().cast<float>();
        ++poses;
      }
      lane_pose[j] = poses - 1;
      const Eigen::Vector3d d_W = X_WS.linear() * ray.d_S;
      packet.org_x[j] = origin_L[0];
      packet.org_y[j] = origin_L[1];
      packet.org_z[j] = origin_L[2];
      packet.dir_x[j] = static_cast<float>(d_W[0]);
      packet.dir_y[j] = static_cast<float>(d_W[1]);
      packet.dir_z[j] = static_cast<float>(d_W[2]);
      packet.tnear[j] = 0.0f;
      packet.tfar[j] = tfar;
      packet.time[j] = ray.time;
    }
    scene->IntersectPacket(packet, lanes);

    const std::int64_t first_id = index * n + first + base;
    // A packet whose rays' segments (origin to target, or to the maximum
    // range) all lie in a box no volume reaches is shaded in clear air:
    // its Segments would all be empty. The box is widened by 1 mm for the
    // float directions' rounding.
    bool clear_air = state.empty();
    if (!clear_air) {
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(kInfinity), hi = -lo;
      for (int j = 0; j < lanes; ++j) {
        const float distance = packet.distance[j];
        const double reach =
            std::isfinite(distance) && distance <= config.max_range_m ? distance : config.max_range_m;
        const Eigen::Vector3d end =
            pose_origin_W[lane_pose[j]] + reach * Eigen::Vector3d(packet.dir_x[j], packet.dir_y[j], packet.dir_z[j]);
        lo = lo.cwiseMin(pose_origin_W[lane_pose[j]]).cwiseMin(end);
        hi = hi.cwiseMax(pose_origin_W[lane_pose[j]]).cwiseMax(end);
      }
      constexpr double kSlack = 1e-3;  // m
      clear_air = !state.MayReach(lo.array() - kSlack, hi.array() + kSlack);
    }
    if (clear_air && open) {
      // The hard returns' noise pairs: ray j's at j in a clear block, at
      // 2 j beside the medium's in a block with a volume.
      const int stride = clear ? 1 : 2;
      const double* range_noise = buffers.noise_first + stride * base;
      const double* intensity_noise = buffers.noise_second + stride * base;
      for (int j = 0; j < lanes; ++j) {
        const float distance = packet.distance[j];
        if (!(std::isfinite(distance) && distance <= config.max_range_m &&
              distance >= config.min_range_m)) {
          continue;
        }
        const double cos_theta = std::abs(packet.dir_x[j] * packet.normal_x[j] +
                                          packet.dir_y[j] * packet.normal_y[j] +
                                          packet.dir_z[j] * packet.normal_z[j]);
        const double rho = geom_reflectivity[static_cast<std::size_t>(packet.geom[j])];
        const double i = config.intensity_scale * rho * cos_theta / (distance * distance);
        const double measured = i + config.receiver_noise * intensity_noise[stride * j];
        const double range = distance + config.range_noise_m * range_noise[stride * j];
        if (!(i > 0.0 && measured >= config.detection_threshold && range >= config.min_range_m)) {
          continue;
        }
        const float normal_W[3] = {packet.normal_x[j], packet.normal_y[j], packet.normal_z[j]};
        emit(rays[j], range, measured, ReturnLabel::kHardTarget, 0, distance, pose_R_WS[lane_pose[j]],
             normal_W);
        ++stats.hard_returns;
        ++stats.points;
      }
      continue;
    }
    const MediumState* air = clear_air ? &kClearAir : &state;
    for (int j = 0; j < lanes; ++j) {
      const CastRay cast{pose_origin_W[lane_pose[j]],
                         {packet.dir_x[j], packet.dir_y[j], packet.dir_z[j]},
                         packet.distance[j],
                         packet.geom[j],
                         {packet.normal_x[j], packet.normal_y[j], packet.normal_z[j]}};
      const std::size_t pair = 2 * static_cast<std::size_t>(base + j);
      const RayResult result = Shade(first_id + j, rays[j], cast, *air, blocked, buffers.segments,
                                     {buffers.noise_first[pair], buffers.noise_second[pair]},
                                     {buffers.noise_first[pair + 1], buffers.noise_second[pair + 1]});
      bool hard = false, soft = false, cover = false;
      for (int k = 0; k < result.count; ++k) {
        const Return& ret = result.returns[k];
        const bool is_hard = ret.label == ReturnLabel::kHardTarget;
        emit(rays[j], ret.range_m, ret.intensity, ret.label, k,
             is_hard ? cast.distance : static_cast<float>(ret.true_range_m), pose_R_WS[lane_pose[j]],
             is_hard ? cast.normal : nullptr);
        hard |= ret.label == ReturnLabel::kHardTarget;
        soft |= ret.label == ReturnLabel::kMedium;
        cover |= ret.label == ReturnLabel::kSensorCover;
      }
      stats.hard_returns += hard;
      stats.medium_returns += soft;
      stats.cover_returns += cover;
      stats.medium_rays += result.crossed;
      stats.points += result.count;
    }
  }
  block_stats[static_cast<std::size_t>(block)] = stats;
}

Lidar::Lidar(const LidarConfig& config, const std::string& mjcf, const std::string& body,
             const Pose& X_BS, std::uint64_t seed, int threads)
    : impl_(std::make_unique<Impl>(config, seed)) {
  config.Validate({}, "lidar " + config.name);
  Impl& s = *impl_;
  s.X_BS = X_BS;
  s.period = static_cast<Timestamp>(std::llround(1e9 / config.rate_hz));
  s.model = sim::LoadMjcf(mjcf, "the world of LiDAR " + config.name);
  const mjModel* m = s.model.get();
  const int body_id = mj_name2id(m, mjOBJ_BODY, body.c_str());
  if (body_id < 0) throw RunError("LiDAR " + config.name + ": no body '" + body + "' in the model");
  s.scene = std::make_unique<RayScene>(m, body_id);
  for (const int b : s.scene->moving_bodies()) s.moving_names.emplace_back(mj_id2name(m, mjOBJ_BODY, b));
  s.geom_reflectivity.resize(static_cast<std::size_t>(m->ngeom));
  for (int g = 0; g < m->ngeom; ++g) {
    const int mat = m->geom_matid[g];
    const char* name = mat >= 0 ? mj_id2name(m, mjOBJ_MATERIAL, mat) : nullptr;
    s.geom_reflectivity[static_cast<std::size_t>(g)] = static_cast<float>(
        name != nullptr ? ReflectivityOf(name, config) : config.default_reflectivity);
  }
  if (config.pattern == ScanPattern::kSpinning) s.BuildSpinningPattern();
  s.arena = threads > 0 ? std::make_unique<tbb::task_arena>(threads) : std::make_unique<tbb::task_arena>();
}

Lidar::~Lidar() = default;

const LidarConfig& Lidar::config() const { return impl_->config; }
Timestamp Lidar::period() const { return impl_->period; }
const std::vector<std::string>& Lidar::moving_bodies() const { return impl_->moving_names; }

LabeledScan Lidar::Scan(std::int64_t index, Timestamp t_start,
                        const std::vector<LidarMotionSample>& motion, const Medium& medium,
                        const LidarOcclusionSchedule& occlusion) {
  Impl& s = *impl_;
  const Timestamp t_end = t_start + s.period;
  if (motion.empty() || motion.front().t > t_start || motion.back().t < t_end) {
    throw RunError("LiDAR " + s.config.name + ": the motion samples do not cover the scan at t = " +
                   std::to_string(ToSeconds(t_start)) + " s");
  }
  for (const auto& m : motion) {
    if (m.X_W_moving.size() != s.moving_names.size()) {
      throw RunError("LiDAR " + s.config.name + ": motion sample with " +
                     std::to_string(m.X_W_moving.size()) + " moving-body poses, expected " +
                     std::to_string(s.moving_names.size()));
    }
  }
  if (s.config.pattern == ScanPattern::kRosette) s.BuildRosettePattern(t_start);
  // In the sensor's own arena: Embree's commit runs its tasks there, on the
  // workers the cast below uses, instead of waking a second pool that then
  // spins beside them.
  s.arena->execute([&] { s.SetMotion(motion, t_start); });

  const int n = static_cast<int>(s.pattern.size());
  const int blocks = (n + kBlockRays - 1) / kBlockRays;
  const std::size_t slots = static_cast<std::size_t>(blocks) * kBlockRays * kMaxReturns;
  if (s.block_points.size() < slots) {
    s.block_points.resize(slots);
    s.block_labels.resize(slots);
    s.block_truth.resize(slots);
  }
  s.block_stats.assign(static_cast<std::size_t>(blocks), LidarScanStats{});
  s.arena->execute([&] {
    tbb::parallel_for(tbb::blocked_range<int>(0, blocks), [&](const tbb::blocked_range<int>& r) {
      Impl::Scratch& buffers = s.scratch.local();
      for (int block = r.begin(); block != r.end(); ++block) {
        s.CastBlock(index, block, t_start, motion, medium, occlusion, buffers);
      }
    });
  });

  // Points in fire order, as a driver delivers them: the blocks' packed
  // points one after the other (sums in block order: the same bits for any
  // thread count; intensities are whole numbers, so their sum is exact
  // anyway).
  LabeledScan out;
  out.scan.t_start = t_start;
  out.scan.sensor = s.config.name;
  out.stats.rays = n;
  for (const LidarScanStats& stats : s.block_stats) {
    out.stats.points += stats.points;
    out.stats.hard_returns += stats.hard_returns;
    out.stats.medium_returns += stats.medium_returns;
    out.stats.cover_returns += stats.cover_returns;
    out.stats.medium_rays += stats.medium_rays;
    out.stats.intensity_sum += stats.intensity_sum;
  }
  out.scan.points.reserve(static_cast<std::size_t>(out.stats.points));
  out.labels.reserve(static_cast<std::size_t>(out.stats.points));
  out.truth.reserve(static_cast<std::size_t>(out.stats.points));
  for (int b = 0; b < blocks; ++b) {
    const std::size_t from = static_cast<std::size_t>(b) * kBlockRays * kMaxReturns;
    const auto count = static_cast<std::ptrdiff_t>(s.block_stats[static_cast<std::size_t>(b)].points);
    const auto points = s.block_points.begin() + static_cast<std::ptrdiff_t>(from);
    const auto labels = s.block_labels.begin() + static_cast<std::ptrdiff_t>(from);
    out.scan.points.insert(out.scan.points.end(), points, points + count);
    out.labels.insert(out.labels.end(), labels, labels + count);
    const auto truth = s.block_truth.begin() + static_cast<std::ptrdiff_t>(from);
    out.truth.insert(out.truth.end(), truth, truth + count);
  }
  return out;
}

}  // namespace gauntlet::sensors
