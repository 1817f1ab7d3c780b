// Tests for sim/src/simulation.cpp
//
// The true IMU signals of every platform against the motion MuJoCo actually
// integrates: finite differences of the ground-truth pose of the IMU site,
// the boxcar mean the harness delivers, and closed forms at rest and on a
// circle. The IMU is moved off the body origin so that the lever-arm terms
// (α × r and ω × (ω × r)) are exercised.
//
// MuJoCo's Euler step is semi-implicit: v[k+1] = v[k] + a[k] dt, then
// q[k+1] = q[k] ⊕ v[k+1] dt. Sample k of Simulation::Step holds the pose q[k],
// the gyro at v[k] and the accelerometer at a[k]. Hence, to rounding,
//   Log(R[k-1]ᵀ R[k]) / dt = ω[k]                      (body rate of step k)
//   (p_B[k+1] - 2 p_B[k] + p_B[k-1]) / dt² = a_B[k]    (body origin)
// while the site p_I = p_B + R r (r = p_BI_B) adds, in the body frame,
//   ½ dt ([ω][α] + [α][ω]) r + ½ dt² [α]² r + O(dt²)
// to its second difference (α = (ω[k+1] - ω[k]) / dt), which the per-step
// tolerances below bound.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "gauntlet/core/frames.h"
#include "gauntlet/core/time.h"
#include "gauntlet/sim/route.h"
#include "gauntlet/sim/simulation.h"
#include "gauntlet/sim/world_info.h"

namespace gauntlet::sim {
namespace {

// IMU site in the body frame, m: 0.32 m from the yaw axis and off every body
// axis, so that yaw, pitch and roll all move it.
const Eigen::Vector3d kImuOffset_B(0.1, 0.3, 0.05);

// Rounding floor for rates from differenced attitudes, rad/s. Measured
// residuals are below 1e-12 rad/s (quaternions normalised at 1e-16, divided
// by dt = 1e-3 s); 1e-9 leaves three orders of margin and is still six
// orders below the error of a sample taken one step off (|α| dt ≈ 1e-3).
constexpr double kRateRoundingRadS = 1e-9;

// Allowance on the specific force, m/s², on top of the lever-arm bound.
// Rounding of the second difference contributes 4 |p| eps / dt² ≈ 3e-9 at
// |p| ≈ 3 m (measured 6e-10). With joint damping D, MuJoCo 2.2.2's Euler
// step integrates the velocities with (M + dt D)⁻¹ f while the
// accelerometer reports M⁻¹ f; the ugv's lightly damped wheels (0.02 N m s)
// make that up to 1.4e-5 (measured). 1e-4 is 7x that and 190x below the
// per-sample white noise of the quietest IMU preset at 1 kHz (mti630:
// 5.9e-4 m/s²/√Hz × √1000 Hz = 0.019 m/s²). Damping that makes the
// accelerometer disagree with the motion by more than this fails here
// (the quadruped's damped legs, 0.3 and 0.2 N m s, give up to 0.35 m/s² at
// foot strikes, 18x that noise).
constexpr double kForceAllowanceMps2 = 1e-4;

// The lever-arm bound covers the leading terms exactly; 10 % covers the
// neglected O(dt²) ones (relative size |ω| dt < 1 %). Measured residuals
// reach 0.80 (ugv), 0.28 (quadrotor) and 0.48 (handheld) of the resulting
// per-step tolerance, and 0.87 for an undamped quadruped.
constexpr double kBoundMargin = 1.1;

NamedRoute WorldRoute(const std::string& world, const std::string& name) {
  for (const NamedRoute& route : LoadWorldInfo(world).routes) {
    if (route.name == name) return route;
  }
  ADD_FAILURE() << "world '" << world << "' has no route '" << name << "'";
  return {};
}

// One run: every physics step's sample and the IMU site's pose X_WI = X_WB X_BI.
struct Recording {
  double dt_s = 0.0;
  Pose X_BI = Pose::Identity();
  std::vector<SimSample> samples;
  std::vector<Pose> X_WI;

  int size() const { return static_cast<int>(samples.size()); }
  Eigen::Vector3d p(int k) const { return X_WI[static_cast<std::size_t>(k)].translation(); }
  Eigen::Matrix3d R(int k) const { return X_WI[static_cast<std::size_t>(k)].linear(); }
  const SimSample& at(int k) const { return samples[static_cast<std::size_t>(k)]; }

  // Rate of step k from the attitudes, IMU frame, rad/s (k >= 1).
  Eigen::Vector3d RateFromPoses(int k) const {
    return LogSO3(R(k - 1).transpose() * R(k)) / dt_s;
  }
  // Site acceleration at step k from positions, world frame, m/s² (1 <= k < size - 1).
  Eigen::Vector3d AccelFromPoses(int k) const {
    return (p(k + 1) - 2.0 * p(k) + p(k - 1)) / (dt_s * dt_s);
  }
  // Specific force at step k from positions, IMU frame, m/s².
  Eigen::Vector3d ForceFromPoses(int k) const {
    return R(k).transpose() * (AccelFromPoses(k) - GravityW());
  }
};

Recording Drive(const std::string& platform, const std::vector<RoutePoint>& route, bool closed,
                double seconds) {
  SimulationConfig config;
  config.world = "calibration_box";
  config.platform = platform;
  config.route = route;
  config.route_closed = closed;
  config.imu_position_B = kImuOffset_B;
  Simulation sim(config);
  Recording r;
  r.dt_s = ToSeconds(sim.step_ns());
  r.X_BI = sim.X_BI();
  const auto steps = static_cast<std::size_t>(std::llround(seconds / r.dt_s));
  r.samples.reserve(steps);
  r.X_WI.reserve(steps);
  for (std::size_t k = 0; k < steps; ++k) {
    r.samples.push_back(sim.Step());
    r.X_WI.push_back(r.samples.back().truth.X_WB * r.X_BI);
  }
  return r;
}

// 10 s of the world's `circle` route (radius 2 m, 1 m/s, 24-gon), one run
// per platform shared by the tests below.
const Recording& CircleRun(const std::string& platform) {
  static std::map<std::string, Recording> runs;
  auto it = runs.find(platform);
  if (it == runs.end()) {
    const NamedRoute route = WorldRoute("calibration_box", "circle");
    it = runs.emplace(platform, Drive(platform, route.points, route.closed, 10.0)).first;
  }
  return it->second;
}

// Per-step tolerance on |f_I - f_fd| at step k (1 <= k < size - 2), m/s².
double ForceTolerance(const Recording& r, int k) {
  const Eigen::Vector3d w = r.RateFromPoses(k);
  const Eigen::Vector3d alpha = (r.RateFromPoses(k + 1) - w) / r.dt_s;
  const double lever = r.X_BI.translation().norm();
  const double bound = r.dt_s * w.norm() * alpha.norm() * lever +
                       0.5 * r.dt_s * r.dt_s * alpha.squaredNorm() * lever;
  return kBoundMargin * bound + kForceAllowanceMps2;
}

std::string PlatformName(const ::testing::TestParamInfo<std::string>& platform) {
  return platform.param;
}

class PlatformImuTest : public ::testing::TestWithParam<std::string> {};

TEST_P(PlatformImuTest, ImuSiteFollowsTheConfiguredPosition) {
  const Recording& r = CircleRun(GetParam());
  EXPECT_TRUE(r.X_BI.translation().isApprox(kImuOffset_B, 1e-15)) << r.X_BI.translation().transpose();
}

TEST_P(PlatformImuTest, GyroEqualsTheRateOfTheIntegratedAttitude) {
  const Recording& r = CircleRun(GetParam());
  ASSERT_GT(r.size(), 9000);
  double worst = 0.0;
  int worst_k = 0;
  for (int k = 1; k < r.size(); ++k) {
    const double e = (r.at(k).w_WI_I - r.RateFromPoses(k)).norm();
    if (e > worst) {
      worst = e;
      worst_k = k;
    }
  }
  EXPECT_LE(worst, kRateRoundingRadS) << "at t = " << ToSeconds(r.at(worst_k).truth.t) << " s";
}

TEST_P(PlatformImuTest, AccelerometerEqualsTheSecondDifferenceOfTheImuSite) {
  const Recording& r = CircleRun(GetParam());
  double worst_excess = -1.0, worst_residual = 0.0, worst_tolerance = 0.0;
  int worst_k = 0;
  for (int k = 1; k + 2 < r.size(); ++k) {
    const double residual = (r.at(k).f_I - r.ForceFromPoses(k)).norm();
    const double tolerance = ForceTolerance(r, k);
    if (residual - tolerance > worst_excess) {
      worst_excess = residual - tolerance;
      worst_residual = residual;
      worst_tolerance = tolerance;
      worst_k = k;
    }
  }
  EXPECT_LE(worst_excess, 0.0) << "|f_I - f_fd| = " << worst_residual << " m/s² > " << worst_tolerance
                               << " at t = " << ToSeconds(r.at(worst_k).truth.t) << " s, f_I = "
                               << r.at(worst_k).f_I.transpose() << ", f_fd = "
                               << r.ForceFromPoses(worst_k).transpose();
}

// The harness's IMU sample centred on step c is the mean of steps
// [c - 2, c + 2] (boxcar over a 5 ms period at 200 Hz). It must equal the
// site's velocity change over the window, Δv / Δt with v[k+1] = (p[k+1] -
// p[k]) / dt, minus gravity, in the IMU frame at c; and the gyro mean the
// rotation over the window. Measured residuals reach 0.55 of the force
// tolerance and 0.67 of the rate tolerance below.
TEST_P(PlatformImuTest, BoxcarMeanEqualsTheVelocityChangeOverTheWindow) {
  const Recording& r = CircleRun(GetParam());
  constexpr int kWindow = 5;
  constexpr int kHalf = kWindow / 2;
  const double dt = r.dt_s;
  double worst_f_excess = -1.0, worst_w_excess = -1.0;
  int worst_f_c = 0, worst_w_c = 0;
  int windows = 0;
  for (int c = kWindow; c + kHalf + 2 < r.size(); c += kWindow) {
    Eigen::Vector3d f_mean = Eigen::Vector3d::Zero(), w_mean = Eigen::Vector3d::Zero();
    for (int k = c - kHalf; k <= c + kHalf; ++k) {
      f_mean += r.at(k).f_I / kWindow;
      w_mean += r.at(k).w_WI_I / kWindow;
    }
    const Eigen::Vector3d dv = (r.p(c + kHalf + 1) - r.p(c + kHalf)) / dt -
                               (r.p(c - kHalf) - r.p(c - kHalf - 1)) / dt;
    const Eigen::Vector3d f_window = r.R(c).transpose() * (dv / (kWindow * dt) - GravityW());

    // Tolerance: the per-step tolerances averaged (the second differences
    // telescope to Δv exactly), plus the turn of the IMU frame within the
    // window, φ_k = Log(R_cᵀ R_k): the mean of (I - Exp(φ_k)) f_k is at
    // most |mean φ_k| |f_c| + mean |φ_k| |f_k - f_c| + mean ½ |φ_k|² |f_k|.
    double tol_f = 0.0, spread = 0.0, second_order = 0.0, w_max = 0.0, alpha_max = 0.0;
    Eigen::Vector3d phi_mean = Eigen::Vector3d::Zero();
    const Eigen::Vector3d f_c = r.ForceFromPoses(c);
    for (int k = c - kHalf; k <= c + kHalf; ++k) {
      const Eigen::Vector3d phi = LogSO3(r.R(c).transpose() * r.R(k));
      const Eigen::Vector3d f_k = r.ForceFromPoses(k);
      tol_f += ForceTolerance(r, k) / kWindow;
      phi_mean += phi / kWindow;
      spread += phi.norm() * (f_k - f_c).norm() / kWindow;
      second_order += 0.5 * phi.squaredNorm() * f_k.norm() / kWindow;
      w_max = std::max(w_max, r.RateFromPoses(k).norm());
      alpha_max = std::max(alpha_max, (r.RateFromPoses(k + 1) - r.RateFromPoses(k)).norm() / dt);
    }
    tol_f += phi_mean.norm() * f_c.norm() + spread + second_order;
    if (const double e = (f_mean - f_window).norm() - tol_f; e > worst_f_excess) {
      worst_f_excess = e;
      worst_f_c = c;
    }

    // Gyro: Log(Π Exp(ω_k dt)) = Σ ω_k dt + ½ Σ_{i<j} ω_i × ω_j dt² + ...;
    // with ω_j - ω_i ≈ (j - i) α dt the commutators sum to at most
    // 10 |ω| |α| dt³ over 5 steps, i.e. 2 |ω| |α| dt² on the mean; 50 %
    // margin for the third-order terms.
    const Eigen::Vector3d w_window =
        LogSO3(r.R(c - kHalf - 1).transpose() * r.R(c + kHalf)) / (kWindow * dt);
    const double tol_w = 1.5 * 2.0 * w_max * alpha_max * dt * dt + kRateRoundingRadS;
    if (const double e = (w_mean - w_window).norm() - tol_w; e > worst_w_excess) {
      worst_w_excess = e;
      worst_w_c = c;
    }
    ++windows;
  }
  ASSERT_GT(windows, 1900);
  EXPECT_LE(worst_f_excess, 0.0) << "specific force, window centred at t = "
                                 << ToSeconds(r.at(worst_f_c).truth.t) << " s";
  EXPECT_LE(worst_w_excess, 0.0) << "angular rate, window centred at t = "
                                 << ToSeconds(r.at(worst_w_c).truth.t) << " s";
}

// At rest the specific force is gravity reversed, seen in the IMU frame:
// f_I = R_WIᵀ (0, 0, g). The `center_hold` route holds the start point; the
// platform has settled for 1 s before t = 0.
TEST_P(PlatformImuTest, SpecificForceAtRestIsGravityInTheImuFrame) {
  const NamedRoute hold = WorldRoute("calibration_box", "center_hold");
  const Recording r = Drive(GetParam(), hold.points, hold.closed, 1.0);
  // The residual is the site's true acceleration, i.e. how still the
  // platform is. The ugv on its wheels, the quadrotor (thrust = m g at zero
  // error) and the handheld rig (the hand carries the full weight) hold
  // exactly: measured below 4e-14 m/s², bound 1e-9 for rounding. The
  // quadruped's legs still creep after the settle: measured 2.7e-4 m/s² at
  // t = 0, halving in about 2 s; bound 1e-3.
  const double tolerance = GetParam() == "quadruped" ? 1e-3 : 1e-9;
  const Eigen::Vector3d up_W(0.0, 0.0, kGravity);
  double worst = 0.0;
  for (int k = 0; k < r.size(); ++k) {
    worst = std::max(worst, (r.at(k).f_I - r.R(k).transpose() * up_W).norm());
  }
  EXPECT_LE(worst, tolerance);
}

INSTANTIATE_TEST_SUITE_P(AllPlatforms, PlatformImuTest,
                         ::testing::Values("ugv", "quadrotor", "quadruped", "handheld"),
                         PlatformName);

// A closed polygon of n points on a circle of radius R about centre, at a
// constant speed.
std::vector<RoutePoint> Circle(const Eigen::Vector3d& centre, double radius_m, double speed_mps,
                               int n) {
  std::vector<RoutePoint> points;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    const Eigen::Vector3d p_W = centre + radius_m * Eigen::Vector3d(std::cos(a), std::sin(a), 0.0);
    points.push_back({p_W, speed_mps, 0.0});
  }
  return points;
}

// Steady turning on a circle: every point of the platform moves on a circle
// about the centre at ω = v / R, so the site's acceleration is
// ω × (ω × r) = -ω² r_I towards the centre, with r_I its horizontal distance
// from the centre, and the IMU turns at ω about the vertical.
class SteadyCircleTest : public ::testing::TestWithParam<std::string> {};

TEST_P(SteadyCircleTest, MeanSpecificForceIsCentripetalAndYawRateIsSpeedOverRadius) {
  const WorldInfo world = LoadWorldInfo("calibration_box");
  Eigen::Vector3d centre = 0.5 * (world.bounds_min + world.bounds_max);
  centre.z() = 0.0;  // the floor
  // At 1 m/s the handheld walks 1.6 steps/s (0.9 + 0.7 v): the 10 s mean
  // holds 16 whole steps and 8 whole strides, so its gait averages out.
  constexpr double kRadiusM = 2.5, kSpeedMps = 1.0;
  const Recording r = Drive(GetParam(), Circle(centre, kRadiusM, kSpeedMps, 72), true, 16.0);
  // Steady after 6 s: the reference reaches 1 m/s within 1.6 s and its
  // filters settle within a few seconds. The mean runs over 10 s (0.64 lap).
  const int first = static_cast<int>(std::lround(6.0 / r.dt_s));
  double radial = 0.0, tangential = 0.0, vertical = 0.0, r_I = 0.0, yaw_rate = 0.0;
  double omega_truth = 0.0;  // rad, heading turned through, from the truth poses
  int n = 0;
  for (int k = first; k < r.size(); ++k) {
    const Eigen::Vector2d out = (r.p(k) - centre).head<2>();
    const Eigen::Vector2d inward = -out.normalized();
    const Eigen::Vector2d along(-inward.y(), inward.x());  // counter-clockwise
    const Eigen::Vector3d f_W = r.R(k) * r.at(k).f_I;
    radial += f_W.head<2>().dot(inward);
    tangential += f_W.head<2>().dot(along);
    vertical += f_W.z();
    r_I += out.norm();
    yaw_rate += (r.R(k) * r.at(k).w_WI_I).z();
    if (k > first) {
      // World-z rate of a ZYX attitude: ω_z = ψ' − φ' sin θ. A rocking trunk
      // (the legged gait) makes the second term matter; from the truth poses.
      const Eigen::Vector3d a0 = RollPitchYaw(r.at(k - 1).truth.X_WB.linear());
      const Eigen::Vector3d a1 = RollPitchYaw(r.at(k).truth.X_WB.linear());
      const double w_z = (WrapAngle(a1.z() - a0.z()) -
                          WrapAngle(a1.x() - a0.x()) * std::sin(0.5 * (a0.y() + a1.y()))) / r.dt_s;
      omega_truth += w_z * r.dt_s;
    }
    ++n;
  }
  radial /= n;
  tangential /= n;
  vertical /= n;
  r_I /= n;
  yaw_rate /= n;
  omega_truth /= (n - 1) * r.dt_s;
  // ω from the attitude the platform actually turned through (truth poses):
  // the drivers hold the commanded v / R = 0.4 rad/s only to their tracking
  // accuracy (the legged trunk turns about 1 % slower), and the closed form
  // is about the IMU, not the controller.
  ASSERT_NEAR(omega_truth, kSpeedMps / kRadiusM, 0.02 * kSpeedMps / kRadiusM);
  const double omega = omega_truth;
  const double centripetal = omega * omega * r_I;
  // The IMU sits 0.3 m left of the body origin, towards the centre: ω² r_I
  // and ω² r_B differ by 13 %. Measured |radial / ω² r_I - 1| is 0.7 %
  // (ugv), 0.05 % (quadrotor) and 0.2 % (handheld), from the polygon (its perimeter is 0.03 %
  // short of the circle's), speed regulation ripple at the corners and the
  // radius wander; bound 2 %.
  EXPECT_NEAR(radial / centripetal, 1.0, 0.02) << "radial " << radial << " m/s², r_I " << r_I << " m";
  // Pointing to the centre: the mean along-track force is Δv / 10 s of the
  // speed ripple, measured below 1e-3 m/s² (0.14°); bound 3° of direction.
  EXPECT_LE(std::abs(tangential), std::tan(3.0 * std::numbers::pi / 180.0) * centripetal)
      << "along-track " << tangential << " m/s²";
  // No vertical acceleration on average: the mean vertical specific force
  // is g. Measured within 9e-5 m/s² (ugv, contact chatter), 1e-5
  // (quadrotor) and 1e-6 (handheld) of g; bound 1e-3 g.
  EXPECT_NEAR(vertical, kGravity, 1e-3 * kGravity);
  // Yaw rate: measured within 3e-5 of the turned-through rate (the polygon
  // and the speed ripple); bound 0.5 %.
  EXPECT_NEAR(yaw_rate / omega, 1.0, 5e-3) << "yaw rate " << yaw_rate << " rad/s";
}

// The quadruped is left out: its trot rocks and yaws the trunk at the gait
// frequency, so its IMU site does not move on a steady circle and the
// closed form does not apply; its IMU is checked step by step above.
INSTANTIATE_TEST_SUITE_P(SmoothPlatforms, SteadyCircleTest, ::testing::Values("ugv", "quadrotor", "handheld"),
                         PlatformName);

// Rotor drag (Faessler et al., RA-L 2018): the thrust is along body z, so
// in the body's x-y plane the accelerometer feels the drag alone,
// f_B,xy = −D v_B,xy with D = 0.4 s⁻¹ (the quadrotor driver's), and in
// steady flight the airframe pitches forward until the thrust holds it:
// tan θ = D v / g. Straight across the room at 0.8 m/s, steady from 4 s
// to 8 s (the reference settles in about 2 s, the stop begins at 9 s).
TEST(QuadrotorRotorDrag, BodyAccelerometerFeelsMinusDTimesTheAirspeedAndTheAirframeTilts) {
  constexpr double kSpeedMps = 0.8, kDrag = 0.4;
  const Recording r = Drive("quadrotor", {{Eigen::Vector3d(-4.5, 0.0, 0.0), kSpeedMps, 0.0},
                                          {Eigen::Vector3d(4.5, 0.0, 0.0), kSpeedMps, 0.0}},
                            false, 8.0);
  const int first = static_cast<int>(std::lround(4.0 / r.dt_s));
  double f_x = 0.0, v_x = 0.0, pitch = 0.0;
  int n = 0;
  for (int k = first; k < r.size(); ++k) {
    const Eigen::Matrix3d R_WB = r.at(k).truth.X_WB.linear();
    const Eigen::Vector3d v_B = R_WB.transpose() * r.at(k).truth.v_WB_W;
    // The IMU is not rotated in the body; its lever arm adds ω × (ω × r),
    // zero on a straight line.
    f_x += (r.X_BI.linear() * r.at(k).f_I).x();
    v_x += v_B.x();
    pitch += RollPitchYaw(R_WB).y();
    ++n;
  }
  f_x /= n;
  v_x /= n;
  pitch /= n;
  ASSERT_NEAR(v_x, kSpeedMps, 0.02 * kSpeedMps);  // steady at the commanded speed
  // The mean along-track acceleration over the window is the speed ripple,
  // below 1e-3 m/s² against D v = 0.32 m/s² (measured: f_x within 0.1 % of
  // −D v); bound 3 %.
  EXPECT_NEAR(f_x, -kDrag * v_x, 0.03 * kDrag * v_x) << "f_x " << f_x << " m/s², v_x " << v_x << " m/s";
  // Nose down (positive pitch about body y in this ZYX convention) by
  // atan(D v / g) = 1.87°; bound 3 %.
  EXPECT_NEAR(pitch, std::atan(kDrag * v_x / kGravity), 0.03 * std::atan(kDrag * v_x / kGravity)) << pitch;
}


// The handheld's cadence rises with the walking speed, f = 0.9 + 0.7 v
// steps/s, so that the IMU holds the speed: the vertical specific force
// bobs at the step frequency. Straight across the room at 0.6 and at
// 1.2 m/s; the frequency is counted from the upward zero crossings of
// f_z − g over the steady part (2 s to 7 s at 0.6 m/s, 2 s to 6 s at
// 1.2 m/s, before the stop), whose count is exact to one crossing: the
// bound is 1.5 crossings over the window.
TEST(HandheldGait, StepFrequencyRisesWithTheWalkingSpeed) {
  for (const double speed : {0.6, 1.2}) {
    const Recording r = Drive("handheld", {{Eigen::Vector3d(-4.5, 0.0, 0.0), speed, 0.0},
                                           {Eigen::Vector3d(4.5, 0.0, 0.0), speed, 0.0}},
                              false, speed < 1.0 ? 7.0 : 6.0);
    const int first = static_cast<int>(std::lround(2.0 / r.dt_s));
    int crossings = 0;
    double v_mean = 0.0;
    for (int k = first + 1; k < r.size(); ++k) {
      const double f0 = (r.R(k - 1) * r.at(k - 1).f_I).z() - kGravity;
      const double f1 = (r.R(k) * r.at(k).f_I).z() - kGravity;
      if (f0 < 0.0 && f1 >= 0.0) ++crossings;
      v_mean += r.at(k).truth.v_WB_W.x();
    }
    v_mean /= r.size() - first - 1;
    const double window_s = (r.size() - first - 1) * r.dt_s;
    const double expected = (0.9 + 0.7 * v_mean) * window_s;
    EXPECT_NEAR(crossings, expected, 1.5) << speed << " m/s: " << crossings << " steps in " << window_s
                                          << " s, mean speed " << v_mean << " m/s";
  }
}

}  // namespace
}  // namespace gauntlet::sim
