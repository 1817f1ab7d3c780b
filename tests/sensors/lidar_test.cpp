// Tests for sensors/lidar/src/lidar.cpp (and lidar_config.cpp): the sensor
// model in closed-form geometry. The sensor sits in calibration_box (inner
// faces at x = ±5, y = ±3, z = 0 and 3) on a handheld rig whose own geoms it
// does not see, and is moved by hand-written motion samples, so every
// expectation is analytic: ranges to the walls, incidence angles, optical
// depths through a slab of smoke, the Hahner soft-return integral by brute
// force, the motion distortion of a sensor at known speed.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numbers>
#include <vector>

#include <gtest/gtest.h>

#include "gauntlet/core/error.h"
#include "gauntlet/sensors/lidar.h"
#include "gauntlet/sim/simulation.h"

namespace gauntlet::sensors {
namespace {

constexpr double kSensorHeight = 1.5;  // m, the sensor's height in the room

// The composed model of the room with a handheld rig (one body, "base").
const std::string& RoomMjcf() {
  static const std::string mjcf = [] {
    sim::SimulationConfig config;
    config.world = "calibration_box";
    config.platform = "handheld";
    config.route = {{Eigen::Vector3d::Zero(), 0.5, 0.0}};
    return sim::Simulation(config).mjcf();
  }();
  return mjcf;
}

// A config with every surface of reflectivity `rho` and no random terms
// unless a test asks for them.
LidarConfig Quiet(const std::string& preset = "os1_64", double rho = 0.5) {
  LidarConfig c = LidarPreset(preset);
  c.reflectivity.clear();
  c.default_reflectivity = rho;
  c.range_noise_m = 0.0;
  c.receiver_noise = 0.0;
  c.medium_range_jitter_m = 0.0;
  return c;
}

// Motion samples at 1 kHz over [0, period] of a sensor moving from p0 at
// velocity v (body axes aligned with W).
std::vector<LidarMotionSample> Motion(Timestamp period, const Eigen::Vector3d& p0,
                                      const Eigen::Vector3d& v = Eigen::Vector3d::Zero()) {
  std::vector<LidarMotionSample> out;
  for (Timestamp t = 0; t <= period; t += 1'000'000) {
    LidarMotionSample s;
    s.t = t;
    s.X_WB = MakePose(Eigen::Matrix3d::Identity(), p0 + v * ToSeconds(t));
    out.push_back(s);
  }
  return out;
}

const Eigen::Vector3d kCentre(0.0, 0.0, kSensorHeight);

// Range from p along unit d to the room's inner faces, and the |cos| of the
// incidence angle there.
// `axis` is the face's normal axis, `edge` the distance along the ray to
// the next face (small near an edge of the room, where a ray may see either).
struct Wall {
  double range;
  double cos_incidence;
  int axis;
  double edge;
};
Wall RoomHit(const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  const double lo[3] = {-5.0, -3.0, 0.0}, hi[3] = {5.0, 3.0, 3.0};
  Wall best{std::numeric_limits<double>::infinity(), 0.0, -1, std::numeric_limits<double>::infinity()};
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) continue;
    const double t = ((d[a] > 0.0 ? hi[a] : lo[a]) - p[a]) / d[a];
    if (t <= 0.0) continue;
    if (t < best.range) {
      best.edge = best.range - t;
      best = {t, std::abs(d[a]), a, best.edge};
    } else {
      best.edge = std::min(best.edge, t - best.range);
    }
  }
  return best;
}

Eigen::Vector3d Xyz(const LidarPoint& p) { return {p.x, p.y, p.z}; }

Medium Everywhere(double alpha) {
  MediumVolume v;
  v.name = "dust";
  v.kind = MediumKind::kDust;  // α independent of wavelength: α_905 = α_550
  v.shape = VolumeShape::kEverywhere;
  v.alpha_550_per_m = alpha;
  v.from = 0;
  v.to = FromSeconds(100.0);
  return Medium({v});
}

// ---------------------------------------------------------------- geometry

// From the centre every return lies on a wall: range error within the range
// noise (σ = 0.015 m: mean within 4σ/√n, sample σ within 5 %), every ray
// returns (the nearest wall is 1.5 m away, intensities far above threshold).
TEST(LidarTest, RangesFromTheCentreMatchTheWalls) {
  LidarConfig config = Quiet();
  config.range_noise_m = 0.015;
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 1);
  const LabeledScan scan = lidar.Scan(0, 0, Motion(lidar.period(), kCentre), Medium(), {});
  ASSERT_EQ(scan.scan.points.size(), static_cast<std::size_t>(config.RaysPerScan()));
  double sum = 0.0, sum2 = 0.0;
  for (std::size_t i = 0; i < scan.scan.points.size(); ++i) {
    ASSERT_EQ(scan.labels[i], ReturnLabel::kHardTarget);
    const Eigen::Vector3d p = Xyz(scan.scan.points[i]);
    const double e = p.norm() - RoomHit(kCentre, p.normalized()).range;
    sum += e;
    sum2 += e * e;
  }
  const double n = static_cast<double>(scan.scan.points.size());
  EXPECT_NEAR(sum / n, 0.0, 4.0 * 0.015 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.015, 0.05 * 0.015);
  EXPECT_EQ(scan.stats.hard_returns, scan.stats.rays);
}

// Each hard return's truth is the geometry without noise: its range is the
// analytic distance to the wall it hit (float: 1e-4 m) and its normal, in
// the sensor frame of its fire time, is that wall's inner normal (facing
// the sensor), for a sensor mounted rolled, pitched and yawed so the frame
// change is exercised. Rays within 1 cm of a room edge are skipped (either
// face may be hit there).
TEST(LidarTest, TruthIsTheNoiseFreeRangeAndTheWallNormal) {
  LidarConfig config = Quiet("vlp16");
  config.range_noise_m = 0.02;
  const Eigen::Matrix3d R_BS = (Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()) *
                                Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitY()) *
                                Eigen::AngleAxisd(-0.1, Eigen::Vector3d::UnitX()))
                                   .toRotationMatrix();
  const Pose X_BS = MakePose(R_BS, Eigen::Vector3d::Zero());
  Lidar lidar(config, RoomMjcf(), "base", X_BS, 1);
  const LabeledScan scan = lidar.Scan(0, 0, Motion(lidar.period(), kCentre), Medium(), {});
  ASSERT_EQ(scan.truth.size(), scan.scan.points.size());
  int checked = 0;
  double noise2 = 0.0;
  for (std::size_t i = 0; i < scan.scan.points.size(); ++i) {
    const Eigen::Vector3d d_S = Xyz(scan.scan.points[i]).normalized();
    const Eigen::Vector3d d_W = R_BS * d_S;
    const Wall wall = RoomHit(kCentre, d_W);
    if (wall.edge < 0.01) continue;
    const PointTruth& truth = scan.truth[i];
    EXPECT_NEAR(truth.range_m, wall.range, 1e-4) << i;
    Eigen::Vector3d n_W = Eigen::Vector3d::Zero();
    n_W[wall.axis] = d_W[wall.axis] > 0.0 ? -1.0 : 1.0;
    const Eigen::Vector3d n_S = R_BS.transpose() * n_W;
    EXPECT_NEAR((Eigen::Vector3d(truth.normal_S[0], truth.normal_S[1], truth.normal_S[2]) - n_S).norm(), 0.0,
                1e-5)
        << i;
    noise2 += std::pow(Xyz(scan.scan.points[i]).norm() - truth.range_m, 2);
    ++checked;
  }
  EXPECT_GT(checked, 16 * 1700);
  // The measured ranges do carry the noise the truth leaves out (σ within 5 %).
  EXPECT_NEAR(std::sqrt(noise2 / checked), 0.02, 0.05 * 0.02);
}

// The scan pattern: ring = beam index at its elevation, azimuth turning
// clockwise from the rear, t growing by one column period per column.
TEST(LidarTest, SpinningPatternOrderAndTiming) {
  const LidarConfig config = Quiet("vlp16");
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 1);
  const LabeledScan scan = lidar.Scan(0, 0, Motion(lidar.period(), kCentre), Medium(), {});
  ASSERT_EQ(scan.scan.points.size(), 16u * 1800u);
  const double column_s = 0.1 / 1800.0;
  for (const std::size_t i : {0ul, 17ul, 450ul * 16 + 3, 1799ul * 16 + 15}) {
    const LidarPoint& p = scan.scan.points[i];
    const std::size_t column = i / 16, beam = i % 16;
    EXPECT_EQ(p.ring, beam);
    EXPECT_NEAR(p.t, column * column_s + beam * 2.304e-6, 1e-7);
    const Eigen::Vector3d d = Xyz(p).normalized();
    EXPECT_NEAR(std::asin(d.z()) * 180.0 / std::numbers::pi, -15.0 + 2.0 * static_cast<double>(beam), 1e-4);
    const double az = std::atan2(d.y(), d.x()) * 180.0 / std::numbers::pi;
    const double expected = 180.0 - 360.0 * static_cast<double>(column) / 1800.0;
    EXPECT_NEAR(std::remainder(az - expected, 360.0), 0.0, 1e-4);
  }
}

// A sensor moving at v along x sees the east wall (x = 5) at 5 - x(t) for a
// ray fired at t: points in the sensor frame of their fire time carry that
// distortion exactly (float coordinates: 1e-4 m).
TEST(LidarTest, MotionDistortionIsExact) {
  const LidarConfig config = Quiet();
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 1);
  const Eigen::Vector3d v(2.0, 0.0, 0.0);
  const Eigen::Vector3d p0(-1.0, 0.0, kSensorHeight);
  const LabeledScan scan = lidar.Scan(0, 0, Motion(lidar.period(), p0, v), Medium(), {});
  int checked = 0;
  for (const LidarPoint& p : scan.scan.points) {
    const Eigen::Vector3d origin = p0 + v * p.t;
    const Wall wall = RoomHit(origin, Xyz(p).normalized());
    EXPECT_NEAR(Xyz(p).norm(), wall.range, 1e-4);
    if (std::abs(p.x - (5.0 - origin.x())) < 1e-3) ++checked;  // on the east wall
  }
  EXPECT_GT(checked, 1000);  // the east wall is in view
}

// A mount rotated and offset on a body that yaws while it drives: each point
// lies on the wall hit by its ray from X_WB(t) X_BS, with X_WB(t) the yaw
// ωt and position p0 + vt of its fire time (the model interpolates 1 kHz
// samples: exact for constant rates), within float precision (1e-4 m).
TEST(LidarTest, MotionDistortionWithARotatedMountAndYaw) {
  const LidarConfig config = Quiet();
  const Pose X_BS = MakePose(Eigen::Matrix3d(FromRollPitchYaw(0.1, -0.2, 0.7)), Eigen::Vector3d(0.3, -0.1, 0.2));
  Lidar lidar(config, RoomMjcf(), "base", X_BS, 1);
  const double omega = 1.5;  // rad/s
  const Eigen::Vector3d p0(-1.0, 0.5, 1.2), v(1.0, -0.5, 0.0);
  const auto X_WB = [&](double t) { return MakePose(Eigen::Matrix3d(RotZ(omega * t)), p0 + v * t); };
  std::vector<LidarMotionSample> motion;
  for (Timestamp t = 0; t <= lidar.period(); t += 1'000'000) {
    LidarMotionSample sample;
    sample.t = t;
    sample.X_WB = X_WB(ToSeconds(t));
    motion.push_back(sample);
  }
  const LabeledScan scan = lidar.Scan(0, 0, motion, Medium(), {});
  ASSERT_GT(scan.scan.points.size(), 60000u);
  double worst = 0.0;
  for (const LidarPoint& p : scan.scan.points) {
    const Pose X_WS = X_WB(p.t) * X_BS;
    const Wall wall = RoomHit(X_WS.translation(), X_WS.linear() * Xyz(p).normalized());
    worst = std::max(worst, std::abs(Xyz(p).norm() - wall.range));
  }
  EXPECT_LT(worst, 1e-4);
}

// An occlusion shorter than a scan (20-50 ms of a 100 ms sweep) removes the
// rays fired while it lasts, to the block of 256 rays (4 columns, 0.4 ms).
TEST(LidarTest, OcclusionShorterThanAScanCoversItsRays) {
  Lidar lidar(Quiet(), RoomMjcf(), "base", Pose::Identity(), 1);
  LidarOcclusion blackout;
  blackout.dropout_probability = 1.0;
  LidarOcclusionSchedule schedule;
  schedule.entries.push_back({20'000'000, 50'000'000, blackout});
  const LabeledScan scan = lidar.Scan(0, 0, Motion(lidar.period(), kCentre), Medium(), schedule);
  int before = 0, after = 0;
  for (const LidarPoint& p : scan.scan.points) {
    EXPECT_FALSE(p.t > 0.0205f && p.t < 0.0495f) << p.t;
    before += p.t < 0.0195f;
    after += p.t > 0.0505f;
  }
  // Every ray outside the event returns: 64 beams × the columns fired then.
  EXPECT_EQ(before, 64 * static_cast<int>(std::ceil(0.0195 / (0.1 / 1024))));
  EXPECT_GT(after, 64 * 500);
}

// Two covers over the same sector: the nearer one ends the ray, whatever
// their order.
TEST(LidarTest, TheNearestCoverWins) {
  Lidar lidar(Quiet(), RoomMjcf(), "base", Pose::Identity(), 1);
  const LidarSector all;
  for (const bool near_first : {true, false}) {
    LidarOcclusion o;
    o.covers.push_back({all, near_first ? 0.8 : 1.2, 0.8});
    o.covers.push_back({all, near_first ? 1.2 : 0.8, 0.8});
    const LabeledScan scan = lidar.Scan(0, 0, Motion(lidar.period(), kCentre), Medium(), o);
    ASSERT_EQ(scan.scan.points.size(), 65536u);
    for (const LidarPoint& p : scan.scan.points) ASSERT_NEAR(Xyz(p).norm(), 0.8, 1e-5);
  }
}

// ---------------------------------------------------------------- medium

// Φ, the standard normal CDF.
double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

// In a homogeneous medium a hard return at range r with incidence θ is
// detected with P_d = Φ((K ρ cosθ e^{-2αr} / r² - threshold) / σ): the count
// of hard returns matches Σ P_d within 4 standard deviations (Σ P(1 - P)).
TEST(LidarTest, HardReturnFractionMatchesDetectionProbability) {
  LidarConfig config = Quiet();
  config.receiver_noise = 1.0;
  config.return_mode = ReturnMode::kDual;  // hard returns counted whatever the medium returns
  const double alpha = 0.86, rho = config.default_reflectivity;
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 3);
  const LabeledScan scan = lidar.Scan(0, 0, Motion(lidar.period(), kCentre), Everywhere(alpha), {});
  // Directions of the pattern from a clear-air scan (every ray returns there).
  Lidar clear(Quiet(), RoomMjcf(), "base", Pose::Identity(), 3);
  const LabeledScan reference = clear.Scan(0, 0, Motion(clear.period(), kCentre), Medium(), {});
  double expected = 0.0, variance = 0.0;
  for (const LidarPoint& p : reference.scan.points) {
    const Wall wall = RoomHit(kCentre, Xyz(p).normalized());
    const double i = config.intensity_scale * rho * wall.cos_incidence / (wall.range * wall.range) *
                     std::exp(-2.0 * alpha * wall.range);
    const double pd = Phi((i - config.detection_threshold) / config.receiver_noise);
    expected += pd;
    variance += pd * (1.0 - pd);
  }
  const auto hard = static_cast<double>(std::count(scan.labels.begin(), scan.labels.end(), ReturnLabel::kHardTarget));
  EXPECT_GT(variance, 100.0);  // the scan spans the detection edge
  EXPECT_NEAR(hard, expected, 4.0 * std::sqrt(variance));
  EXPECT_EQ(scan.stats.hard_returns, static_cast<std::int64_t>(hard));
}

// The soft return of a homogeneous medium around the sensor, by brute force
// of DESIGN §3 (Hahner et al.): P(R) = ∫ β ξ(r) e^{-2αr} / r² sin²(π(R - r)/cτ)
// dr over [R - cτ, R], with intensity K π max P. The echo of a hard target
// at R0 peaks at R0 + cτ/2, and a receiver calibrated on hard targets reads
// R0: the medium return is read at the maximising R less cτ/2. Steps of
// 1 mm for r and R.
struct Peak {
  double range;
  double strength;
};
Peak SoftPeak(double alpha) {
  const double L = 299792458.0 * 20e-9;
  const double beta = 0.046 * alpha / std::log(20.0);
  Peak best{0.0, 0.0};
  for (double R = 0.9; R < 12.0; R += 1e-3) {
    double sum = 0.0;
    for (double r = std::max(0.9, R - L); r < R; r += 1e-3) {
      const double xi = std::clamp((r - 0.9) / 0.1, 0.0, 1.0);
      const double w = std::sin(std::numbers::pi * (R - r) / L);
      sum += beta * xi * std::exp(-2.0 * alpha * r) / (r * r) * w * w * 1e-3;
    }
    if (sum > best.strength) best = {R, sum};
  }
  best.range -= 0.5 * L;
  best.strength *= std::numbers::pi;
  return best;
}

// Dense smoke (α = 2/m): few hard returns, a shell of medium returns at the
// predicted range (table interpolation: 0.05 m) and intensity (5 %; the
// intensity is quantised to integers, so ±0.5 more).
TEST(LidarTest, SoftReturnsAppearAtThePredictedRange) {
  LidarConfig config = Quiet();
  const double alpha = 2.0;
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 5);
  const LabeledScan scan = lidar.Scan(0, 0, Motion(lidar.period(), kCentre), Everywhere(alpha), {});
  const Peak peak = SoftPeak(alpha);
  ASSERT_GT(peak.range, 1.0);
  ASSERT_LT(peak.range, 2.0);
  const double intensity = config.intensity_scale * peak.strength;
  int medium = 0;
  for (std::size_t i = 0; i < scan.scan.points.size(); ++i) {
    if (scan.labels[i] != ReturnLabel::kMedium) continue;
    ++medium;
    EXPECT_NEAR(Xyz(scan.scan.points[i]).norm(), peak.range, 0.05);
    EXPECT_NEAR(scan.scan.points[i].intensity, intensity, 0.05 * intensity + 0.5);
  }
  // Walls 1.5-6 m away return K ρ cosθ e^{-4r}/r² < 12500 e^{-6}/2.25 = 13.8
  // at best, below the soft return's ~K π max P: medium returns dominate.
  EXPECT_GT(medium, config.RaysPerScan() * 9 / 10);
  EXPECT_LT(scan.stats.hard_returns, config.RaysPerScan() / 10);
}

// A smoke slab over x in [2, 4] (all y, z): rays that cross it reach the
// east wall with intensity × exp(-2 α L), L = 2 / |d_x|; rays that do not
// cross it are untouched (exactly the clear-air intensity). Intensities are
// quantised to integers: ±1.
TEST(LidarTest, OnlyRaysThroughSmokeAreAttenuated) {
  LidarConfig config = Quiet();
  config.intensity_scale = 12000.0;  // east-wall intensities up to 240: no clipping
  config.return_mode = ReturnMode::kDual;
  const double alpha = 0.3;
  MediumVolume slab;
  slab.name = "slab";
  slab.kind = MediumKind::kDust;
  slab.shape = VolumeShape::kBox;
  slab.center_W = {3.0, 0.0, 1.5};
  slab.half_extents_m = {1.0, 10.0, 10.0};
  slab.alpha_550_per_m = alpha;
  slab.to = FromSeconds(10.0);
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 2);
  const auto motion = Motion(lidar.period(), kCentre);
  const LabeledScan clear = lidar.Scan(0, 0, motion, Medium(), {});
  const LabeledScan smoke = lidar.Scan(0, 0, motion, Medium({slab}), {});
  // Hard returns of the smoky scan by ray: (time, ring) identifies the ray.
  std::size_t j = 0;
  int crossed = 0, untouched = 0;
  for (const LidarPoint& c : clear.scan.points) {
    while (j < smoke.scan.points.size() &&
           (smoke.scan.points[j].t < c.t ||
            (smoke.scan.points[j].t == c.t && smoke.scan.points[j].ring < c.ring) ||
            smoke.labels[j] != ReturnLabel::kHardTarget)) {
      ++j;
    }
    ASSERT_LT(j, smoke.scan.points.size());
    const LidarPoint& s = smoke.scan.points[j];
    ASSERT_EQ(s.t, c.t);
    ASSERT_EQ(s.ring, c.ring);
    const Eigen::Vector3d d = Xyz(c).normalized();
    if (c.x > 4.5) {  // on the east wall: crossed the slab
      const double expected = std::round(c.intensity) * std::exp(-2.0 * alpha * 2.0 / d.x());
      EXPECT_NEAR(s.intensity, expected, 1.0);
      ++crossed;
    } else if (c.x < 1.9) {
      EXPECT_EQ(s.intensity, c.intensity);
      ++untouched;
    }
  }
  EXPECT_GT(crossed, 1000);
  EXPECT_GT(untouched, 10000);
  // The crossing count: every ray returns in clear air (noise-free), and a
  // ray's path crosses the slab exactly when it ends beyond x = 2.
  ASSERT_EQ(clear.stats.points, config.RaysPerScan());
  const auto beyond = std::count_if(clear.scan.points.begin(), clear.scan.points.end(),
                                    [](const LidarPoint& c) { return c.x > 2.0f; });
  EXPECT_EQ(smoke.stats.medium_rays, beyond);
  EXPECT_EQ(clear.stats.medium_rays, 0);
}

// With the sensor's noise on, a ray's draws are its own whichever path
// shades it: a block in clear air, a packet no volume reaches in a block
// with one, or a ray shaded beside the medium. So a volume outside the
// room changes no bit of the scan, and a slab inside it changes no bit of
// the rays that end before it (x < 2 - 0.05; the 0.05 m margin keeps the
// comparison off rays whose noisy point lands just short of the slab).
TEST(LidarTest, NoisyDrawsDoNotDependOnTheMedium) {
  LidarConfig config = LidarPreset("os1_64");
  config.reflectivity.clear();
  config.default_reflectivity = 0.5;
  ASSERT_GT(config.range_noise_m, 0.0);
  ASSERT_GT(config.receiver_noise, 0.0);
  MediumVolume slab;
  slab.name = "slab";
  slab.kind = MediumKind::kDust;
  slab.shape = VolumeShape::kBox;
  slab.half_extents_m = {1.0, 10.0, 10.0};
  slab.alpha_550_per_m = 0.3;
  slab.to = FromSeconds(10.0);
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 2);
  const auto motion = Motion(lidar.period(), kCentre);
  const LabeledScan clear = lidar.Scan(3, 0, motion, Medium(), {});
  slab.center_W = {30.0, 0.0, 1.5};  // outside the room: no ray reaches it
  const LabeledScan outside = lidar.Scan(3, 0, motion, Medium({slab}), {});
  ASSERT_EQ(outside.scan.points.size(), clear.scan.points.size());
  EXPECT_EQ(std::memcmp(outside.scan.points.data(), clear.scan.points.data(),
                        clear.scan.points.size() * sizeof(LidarPoint)),
            0);
  EXPECT_EQ(std::memcmp(outside.truth.data(), clear.truth.data(), clear.truth.size() * sizeof(PointTruth)), 0);
  EXPECT_EQ(outside.labels, clear.labels);
  EXPECT_EQ(outside.stats.medium_rays, 0);

  slab.center_W = {3.0, 0.0, 1.5};  // the slab 2 < x < 4
  const LabeledScan inside = lidar.Scan(3, 0, motion, Medium({slab}), {});
  EXPECT_GT(inside.stats.medium_rays, 1000);
  std::size_t j = 0;
  int compared = 0;
  for (const LidarPoint& c : clear.scan.points) {
    // The smoky scan's hard return of the same ray, if it has one.
    while (j < inside.scan.points.size() &&
           (inside.scan.points[j].t < c.t || (inside.scan.points[j].t == c.t && inside.scan.points[j].ring < c.ring) ||
            inside.labels[j] != ReturnLabel::kHardTarget)) {
      ++j;
    }
    if (c.x >= 1.95f) continue;
    ASSERT_LT(j, inside.scan.points.size());
    const LidarPoint& s = inside.scan.points[j];
    ASSERT_EQ(s.t, c.t);
    ASSERT_EQ(s.ring, c.ring);
    EXPECT_EQ(std::memcmp(&s, &c, sizeof(LidarPoint)), 0) << "ray at t " << c.t << ", ring " << c.ring;
    ++compared;
  }
  EXPECT_GT(compared, 10000);
}

// A ray's hard and medium returns draw different noise (pairs 2 id and
// 2 id + 1): in dual mode in dust, the range errors of the two returns of a
// ray, each against the same ray of a noise-free twin, are uncorrelated
// (|r| < 4/sqrt(N), N rays with both returns in both scans); one shared
// draw would make r = 1.
TEST(LidarTest, HardAndMediumReturnsDrawIndependentNoise) {
  LidarConfig noisy = LidarPreset("os1_64");
  noisy.reflectivity.clear();
  noisy.default_reflectivity = 0.5;
  noisy.return_mode = ReturnMode::kDual;
  LidarConfig quiet = Quiet("os1_64", 0.5);
  quiet.return_mode = ReturnMode::kDual;
  const Medium dust = Everywhere(0.3);
  const auto motion = Motion(PeriodFromRate(noisy.rate_hz), kCentre);
  const LabeledScan a = Lidar(noisy, RoomMjcf(), "base", Pose::Identity(), 4).Scan(0, 0, motion, dust, {});
  const LabeledScan b = Lidar(quiet, RoomMjcf(), "base", Pose::Identity(), 4).Scan(0, 0, motion, dust, {});
  // Each ray's hard and medium ranges, by (fire time, ring).
  using Ray = std::pair<float, int>;
  const auto ranges = [](const LabeledScan& scan) {
    std::map<Ray, std::pair<double, double>> by_ray;
    for (std::size_t i = 0; i < scan.scan.points.size(); ++i) {
      const LidarPoint& p = scan.scan.points[i];
      auto& r = by_ray.try_emplace(Ray{p.t, p.ring}, std::numeric_limits<double>::quiet_NaN(),
                                    std::numeric_limits<double>::quiet_NaN())
                      .first->second;
      if (scan.labels[i] == ReturnLabel::kHardTarget) r.first = Xyz(p).norm();
      if (scan.labels[i] == ReturnLabel::kMedium) r.second = Xyz(p).norm();
    }
    return by_ray;
  };
  const auto with_noise = ranges(a), without = ranges(b);
  std::vector<double> hard_error, medium_error;
  for (const auto& [ray, r] : with_noise) {
    const auto twin = without.find(ray);
    if (twin == without.end()) continue;
    const auto& q = twin->second;
    if (std::isnan(r.first) || std::isnan(r.second) || std::isnan(q.first) || std::isnan(q.second)) continue;
    hard_error.push_back(r.first - q.first);
    medium_error.push_back(r.second - q.second);
  }
  const double n = static_cast<double>(hard_error.size());
  ASSERT_GT(n, 5000.0);
  double mh = 0.0, mm = 0.0;
  for (std::size_t i = 0; i < hard_error.size(); ++i) {
    mh += hard_error[i] / n;
    mm += medium_error[i] / n;
  }
  double shm = 0.0, shh = 0.0, smm = 0.0;
  for (std::size_t i = 0; i < hard_error.size(); ++i) {
    shm += (hard_error[i] - mh) * (medium_error[i] - mm);
    shh += (hard_error[i] - mh) * (hard_error[i] - mh);
    smm += (medium_error[i] - mm) * (medium_error[i] - mm);
  }
  const double r = shm / std::sqrt(shh * smm);
  RecordProperty("rays_with_both", static_cast<int>(n));
  RecordProperty("correlation", std::to_string(r));
  EXPECT_LT(std::abs(r), 4.0 / std::sqrt(n));
  // The errors are the configured noise: σ of the hard ones within 5 %.
  EXPECT_NEAR(std::sqrt(shh / n), noisy.range_noise_m, 0.05 * noisy.range_noise_m);
}

// ---------------------------------------------------------------- occlusion

// A cover over the left quarter (azimuth 45.2-135.2°): beyond the minimum range
// the rays there return at the cover (label 2), nearer they return nothing;
// dirt scales intensities by the square of its transmission; a blackout
// leaves nothing; dropouts remove the expected fraction (4σ binomial).
TEST(LidarTest, SensorSideOcclusion) {
  LidarConfig config = Quiet();
  config.intensity_scale = 12000.0;
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 4);
  const auto motion = Motion(lidar.period(), kCentre);
  const LabeledScan clear = lidar.Scan(0, 0, motion, Medium(), {});
  // Bounds between two columns (every 360/1024°), so no ray lies on an edge.
  const LidarSector left{45.2, 135.2, -90.0, 90.0};
  const auto in_left = [&](const LidarPoint& p) {
    const double az = std::atan2(p.y, p.x) * 180.0 / std::numbers::pi;
    return az >= 45.2 && az <= 135.2;
  };
  const auto in_left_count = std::count_if(clear.scan.points.begin(), clear.scan.points.end(), in_left);
  ASSERT_GT(in_left_count, 10000);

  LidarOcclusion near_cover;
  near_cover.covers.push_back({left, 0.2, 0.8});  // inside the 0.5 m minimum range
  const LabeledScan a = lidar.Scan(0, 0, motion, Medium(), near_cover);
  EXPECT_EQ(static_cast<std::int64_t>(a.scan.points.size()),
            static_cast<std::int64_t>(clear.scan.points.size()) - in_left_count);
  EXPECT_TRUE(std::none_of(a.scan.points.begin(), a.scan.points.end(), in_left));

  LidarOcclusion far_cover;
  far_cover.covers.push_back({left, 0.8, 0.8});
  const LabeledScan b = lidar.Scan(0, 0, motion, Medium(), far_cover);
  EXPECT_EQ(b.stats.cover_returns, in_left_count);
  for (std::size_t i = 0; i < b.scan.points.size(); ++i) {
    if (b.labels[i] == ReturnLabel::kSensorCover) {
      EXPECT_NEAR(Xyz(b.scan.points[i]).norm(), 0.8, 1e-5);
    }
  }

  LidarOcclusion dirt;
  dirt.dirt.push_back({left, 0.5});
  const LabeledScan c = lidar.Scan(0, 0, motion, Medium(), dirt);
  ASSERT_EQ(c.scan.points.size(), clear.scan.points.size());
  for (std::size_t i = 0; i < c.scan.points.size(); ++i) {
    if (clear.scan.points[i].intensity >= 255.0f) continue;  // clipped: the true value is unknown
    const double expected = in_left(clear.scan.points[i]) ? 0.25 * clear.scan.points[i].intensity
                                                          : clear.scan.points[i].intensity;
    EXPECT_NEAR(c.scan.points[i].intensity, expected, 1.0)
        << clear.scan.points[i].x << " " << clear.scan.points[i].y << " " << clear.scan.points[i].z;
  }

  LidarOcclusion blackout;
  blackout.dropout_probability = 1.0;
  EXPECT_TRUE(lidar.Scan(0, 0, motion, Medium(), blackout).scan.points.empty());

  LidarOcclusion dropouts;
  dropouts.dropout_probability = 0.3;
  const auto kept = static_cast<double>(lidar.Scan(0, 0, motion, Medium(), dropouts).scan.points.size());
  const double n = static_cast<double>(clear.scan.points.size());
  EXPECT_NEAR(kept, 0.7 * n, 4.0 * std::sqrt(n * 0.3 * 0.7));
}

// A cover is shaded as a target facing the sensor, i = K ρ / R² × T² × w:
// - one of reflectivity 0 blocks its rays and returns nothing;
// - one at 4 m over the left quarter, where the wall (y = 3 m) lies 3-4.24 m
//   away, returns only on the rays whose wall is farther than 4 m; the
//   nearer wall returns on the others (RoomHit);
// - at 0.8 m with ρ = 0.01: 12000 × 0.01 / 0.64 = 187.5 counts; dirt of
//   one-way transmission 0.5 takes it to a quarter, and dust of α = 0.3/m
//   everywhere by exp(−2 × 0.3 × 0.8), the ray's two-way path to the cover.
// Counts are quantised to whole numbers: within 0.5 + 1e-6.
TEST(LidarTest, CoversAreShadedAndDetectedLikeTargets) {
  LidarConfig config = Quiet();
  config.intensity_scale = 12000.0;
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 2);
  const auto motion = Motion(lidar.period(), kCentre);
  const LidarSector left{45.2, 135.2, -90.0, 90.0};
  const auto in_left = [&](const LidarPoint& p) {
    const double az = std::atan2(p.y, p.x) * 180.0 / std::numbers::pi;
    return az >= 45.2 && az <= 135.2;
  };
  const LabeledScan clear = lidar.Scan(0, 0, motion, Medium(), {});
  const auto in_left_count = std::count_if(clear.scan.points.begin(), clear.scan.points.end(), in_left);
  ASSERT_GT(in_left_count, 10000);

  LidarOcclusion black;
  black.covers.push_back({left, 0.8, 0.0});
  const LabeledScan a = lidar.Scan(0, 0, motion, Medium(), black);
  EXPECT_EQ(a.stats.cover_returns, 0);
  EXPECT_TRUE(std::none_of(a.scan.points.begin(), a.scan.points.end(), in_left));

  LidarOcclusion far;
  far.covers.push_back({left, 4.0, 0.8});
  const LabeledScan b = lidar.Scan(0, 0, motion, Medium(), far);
  ASSERT_EQ(b.scan.points.size(), clear.scan.points.size());
  int covers = 0, walls = 0;
  for (std::size_t i = 0; i < b.scan.points.size(); ++i) {
    if (!in_left(b.scan.points[i])) continue;
    const Eigen::Vector3d d = Xyz(b.scan.points[i]).normalized();
    const Wall wall = RoomHit(kCentre, d);
    if (std::abs(wall.range - 4.0) < 1e-3) continue;  // on the boundary: either is right
    if (b.labels[i] == ReturnLabel::kSensorCover) {
      ++covers;
      EXPECT_GT(wall.range, 4.0);
      EXPECT_NEAR(Xyz(b.scan.points[i]).norm(), 4.0, 1e-5);
    } else {
      ++walls;
      EXPECT_EQ(b.labels[i], ReturnLabel::kHardTarget);
      EXPECT_LT(wall.range, 4.0);
    }
  }
  EXPECT_GT(covers, 1000);
  EXPECT_GT(walls, 1000);

  const auto cover_intensity = [&](const LidarOcclusion& o, const Medium& medium) {
    const LabeledScan scan = lidar.Scan(0, 0, motion, medium, o);
    double lo = 1e9, hi = -1e9;
    int n = 0;
    for (std::size_t i = 0; i < scan.scan.points.size(); ++i) {
      if (scan.labels[i] != ReturnLabel::kSensorCover) continue;
      lo = std::min(lo, static_cast<double>(scan.scan.points[i].intensity));
      hi = std::max(hi, static_cast<double>(scan.scan.points[i].intensity));
      ++n;
    }
    EXPECT_EQ(n, in_left_count);
    return std::pair{lo, hi};
  };
  LidarOcclusion dim;
  dim.covers.push_back({left, 0.8, 0.01});
  LidarOcclusion dim_dirty = dim;
  dim_dirty.dirt.push_back({left, 0.5});
  const double i0 = 12000.0 * 0.01 / (0.8 * 0.8);
  struct Case {
    double expected;
    const LidarOcclusion* occlusion;
    Medium medium;
  };
  const std::vector<Case> cases = {{i0, &dim, Medium()},
                                   {0.25 * i0, &dim_dirty, Medium()},
                                   {i0 * std::exp(-2.0 * 0.3 * 0.8), &dim, Everywhere(0.3)}};
  for (const Case& c : cases) {
    const auto [lo, hi] = cover_intensity(*c.occlusion, c.medium);
    EXPECT_NEAR(lo, c.expected, 0.5 + 1e-6);
    EXPECT_NEAR(hi, c.expected, 0.5 + 1e-6);
  }
}

// A return whose measured range falls below the minimum range is not
// reported: with the medium returns' range jitter at 1 m (σ) in dust of
// α = 2/m, where the medium's echoes peak within a metre of the sensor,
// no point lies nearer than the 0.5 m minimum and none behind the sensor
// (a point behind it would sit on the far side of its ring's cone).
TEST(LidarTest, NoPointNearerThanTheMinimumRange) {
  LidarConfig config = LidarPreset("os1_64");
  config.medium_range_jitter_m = 1.0;
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 2);
  const LabeledScan scan = lidar.Scan(0, 0, Motion(lidar.period(), kCentre), Everywhere(2.0), {});
  ASSERT_GT(scan.stats.medium_returns, 1000);
  for (const LidarPoint& p : scan.scan.points) {
    EXPECT_GE(Xyz(p).norm(), config.min_range_m - 1e-6);
    const double elevation = config.elevations_deg[static_cast<std::size_t>(p.ring)];
    if (std::abs(elevation) > 1.0) {
      EXPECT_GT(p.z * elevation, 0.0) << "ring " << p.ring;
    }
  }
}

// Wrapping sectors: from 135° counter-clockwise to -135° is the rear quarter.
TEST(LidarTest, SectorsWrapAroundTheRear) {
  const LidarSector rear{135.0, -135.0, -10.0, 10.0};
  EXPECT_TRUE(rear.Contains(180.0, 0.0));
  EXPECT_TRUE(rear.Contains(-170.0, 0.0));
  EXPECT_FALSE(rear.Contains(0.0, 0.0));
  EXPECT_FALSE(rear.Contains(180.0, 20.0));
  EXPECT_TRUE(LidarSector{}.Contains(0.0, 0.0));
}

// ---------------------------------------------------------------- determinism

bool SamePoints(const LidarScan& a, const LidarScan& b) {
  if (a.points.size() != b.points.size()) return false;
  for (std::size_t i = 0; i < a.points.size(); ++i) {
    const LidarPoint &p = a.points[i], &q = b.points[i];
    if (p.x != q.x || p.y != q.y || p.z != q.z || p.intensity != q.intensity || p.t != q.t ||
        p.ring != q.ring || p.return_index != q.return_index) {
      return false;
    }
  }
  return true;
}

// With every random term on, in smoke and moving: 1 and 2 threads give the
// same points; another seed gives others.
TEST(LidarTest, OutputDoesNotDependOnThreads) {
  LidarConfig config = LidarPreset("os1_64");
  config.dropout_probability = 0.05;
  config.return_mode = ReturnMode::kDual;
  const auto motion = Motion(PeriodFromRate(config.rate_hz), {-1.0, 0.5, 1.2}, {1.5, 0.3, 0.0});
  Lidar one(config, RoomMjcf(), "base", Pose::Identity(), 9, 1);
  Lidar two(config, RoomMjcf(), "base", Pose::Identity(), 9, 2);
  Lidar other(config, RoomMjcf(), "base", Pose::Identity(), 10, 2);
  const Medium medium = Everywhere(0.4);
  const LabeledScan a = one.Scan(3, 0, motion, medium, {});
  const LabeledScan b = two.Scan(3, 0, motion, medium, {});
  EXPECT_TRUE(SamePoints(a.scan, b.scan));
  EXPECT_EQ(a.labels, b.labels);
  EXPECT_FALSE(SamePoints(a.scan, other.Scan(3, 0, motion, medium, {}).scan));
}

// The strongest and last modes report, ray by ray, what the dual mode
// reports: the stronger of its two returns, and its hard one (or its only
// one). Every ray draws the same noise in every mode, so the points agree to
// the bit. This also holds the sensor to its shortcuts: it integrates a
// medium's echo only where a bound says it could be detected, or (strongest
// mode) could beat the hard return, or (last mode) there is no hard return.
// A smoke box by one wall (a single layer) and a dense sphere partly inside
// it (several segments) give both kinds of ray: ones whose echo wins and
// ones whose echo is reported only in the dual mode.
TEST(LidarTest, StrongestAndLastModesPickFromTheDualReturns) {
  MediumVolume box;
  box.name = "smoke";
  box.shape = VolumeShape::kBox;
  box.center_W = {3.0, 0.0, 1.5};
  box.half_extents_m = {1.5, 2.5, 1.5};
  box.alpha_550_per_m = 0.4;
  box.to = FromSeconds(100.0);
  MediumVolume ball = box;
  ball.name = "plume";
  ball.shape = VolumeShape::kSphere;
  ball.center_W = {-2.0, -1.0, 1.5};
  ball.radius_m = 1.2;
  ball.alpha_550_per_m = 2.0;
  const Medium medium({box, ball});
  const auto motion = Motion(PeriodFromRate(10.0), kCentre);
  const auto scan = [&](ReturnMode mode) {
    LidarConfig config = LidarPreset("os1_64");
    config.return_mode = mode;
    Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 4, 2);
    return lidar.Scan(0, 0, motion, medium, {});
  };
  const LabeledScan dual = scan(ReturnMode::kDual);
  const LabeledScan strongest = scan(ReturnMode::kStrongest);
  const LabeledScan last = scan(ReturnMode::kLast);
  // A ray's returns are consecutive points with the same ring and time.
  const auto rays_of = [](const LabeledScan& s) {
    std::vector<std::pair<std::pair<std::uint16_t, float>, std::vector<std::size_t>>> rays;
    for (std::size_t i = 0; i < s.scan.points.size(); ++i) {
      const auto key = std::make_pair(s.scan.points[i].ring, s.scan.points[i].t);
      if (rays.empty() || rays.back().first != key) rays.push_back({key, {}});
      rays.back().second.push_back(i);
    }
    return rays;
  };
  const auto same = [](const LabeledScan& a, std::size_t i, const LabeledScan& b, std::size_t j) {
    const LidarPoint &p = a.scan.points[i], &q = b.scan.points[j];
    return p.x == q.x && p.y == q.y && p.z == q.z && p.intensity == q.intensity && a.labels[i] == b.labels[j];
  };
  const auto dual_rays = rays_of(dual), strongest_rays = rays_of(strongest), last_rays = rays_of(last);
  ASSERT_EQ(strongest_rays.size(), dual_rays.size());
  ASSERT_EQ(last_rays.size(), dual_rays.size());
  int echo_wins = 0, echo_only_in_dual = 0;
  for (std::size_t r = 0; r < dual_rays.size(); ++r) {
    const auto& [key, both] = dual_rays[r];
    ASSERT_EQ(strongest_rays[r].first, key);
    ASSERT_EQ(last_rays[r].first, key);
    ASSERT_EQ(strongest_rays[r].second.size(), 1u);
    ASSERT_EQ(last_rays[r].second.size(), 1u);
    // Dual: the stronger first.
    EXPECT_TRUE(same(strongest, strongest_rays[r].second[0], dual, both[0])) << "ray " << r;
    std::size_t hard_or_only = both[0];
    for (const std::size_t i : both) {
      if (dual.labels[i] == ReturnLabel::kHardTarget) hard_or_only = i;
    }
    EXPECT_TRUE(same(last, last_rays[r].second[0], dual, hard_or_only)) << "ray " << r;
    echo_wins += dual.labels[both[0]] == ReturnLabel::kMedium;
    echo_only_in_dual += both.size() == 2 && dual.labels[both[1]] == ReturnLabel::kMedium;
  }
  EXPECT_GT(echo_wins, 200);
  EXPECT_GT(echo_only_in_dual, 200);
}

// The rosette stays inside its 38.4° cone and does not repeat from one scan
// to the next.
TEST(LidarTest, RosetteCoversItsConeWithoutRepeating) {
  const LidarConfig config = Quiet("livox_rosette");
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 1);
  const Timestamp period = lidar.period();
  std::vector<LidarMotionSample> motion = Motion(2 * period, kCentre);
  const LabeledScan a = lidar.Scan(0, 0, motion, Medium(), {});
  const LabeledScan b = lidar.Scan(1, period, motion, Medium(), {});
  ASSERT_EQ(a.scan.points.size(), 10000u);
  double max_off_axis = 0.0;
  for (const LidarPoint& p : a.scan.points) {
    max_off_axis = std::max(max_off_axis, std::acos(Xyz(p).normalized().x()) * 180.0 / std::numbers::pi);
  }
  EXPECT_LE(max_off_axis, 19.2 + 1e-6);
  EXPECT_GT(max_off_axis, 18.0);
  EXPECT_FALSE(SamePoints(a.scan, b.scan));
}

// ---------------------------------------------------------------- config

TEST(LidarConfigTest, PresetsAreValidAndUnknownNamesListTheValidOnes) {
  for (const auto& name : LidarPresetNames()) EXPECT_NO_THROW(LidarPreset(name).Validate());
  EXPECT_EQ(LidarPreset("os1_64").RaysPerScan(), 64 * 1024);
  EXPECT_EQ(LidarPreset("vlp16").RaysPerScan(), 16 * 1800);
  try {
    LidarPreset("hdl64");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("hdl64: unknown; valid: livox_rosette, os1_128, os1_64, vlp16"),
              std::string::npos)
        << e.what();
  }
}

TEST(LidarConfigTest, ValidateNamesFieldValueAndRule) {
  LidarConfig c = LidarPreset("os1_64");
  c.max_range_m = 0.2;
  try {
    c.Validate({"s.yaml", 4, 3}, "sensors.lidar");
    FAIL();
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "s.yaml:4:3: sensors.lidar.max_range_m = 0.2: must be > min_range_m (0.5)");
  }
  c = LidarPreset("vlp16");
  c.beam_fire_interval_s = 1e-4;
  EXPECT_THROW(c.Validate(), InputError);
}

// Reflectivity by the longest known suffix of the material name.
TEST(LidarConfigTest, ReflectivityComesFromMaterialNames) {
  LidarConfig config = Quiet();
  config.reflectivity = {{"target", 0.9}, {"concrete", 0.2}};
  config.default_reflectivity = 0.1;
  config.intensity_scale = 1000.0;
  Lidar lidar(config, RoomMjcf(), "base", Pose::Identity(), 1);
  const LabeledScan scan = lidar.Scan(0, 0, Motion(lidar.period(), kCentre), Medium(), {});
  int walls = 0;
  for (const LidarPoint& p : scan.scan.points) {
    const Eigen::Vector3d d = Xyz(p).normalized();
    const Wall wall = RoomHit(kCentre, d);
    if (wall.edge < 0.01) continue;  // within 1 cm of an edge of the room
    // calibration_box_target on the walls, _concrete on the floor, _drywall
    // (not in the table: default) on the ceiling.
    const double rho = wall.axis != 2 ? 0.9 : d.z() < 0.0 ? 0.2 : 0.1;
    const double expected = std::min(255.0, std::round(1000.0 * rho * wall.cos_incidence / (wall.range * wall.range)));
    EXPECT_NEAR(p.intensity, expected, 1.0) << p.x << " " << p.y << " " << p.z;
    walls += rho == 0.9;
  }
  EXPECT_GT(walls, 10000);
}

}  // namespace
}  // namespace gauntlet::sensors
