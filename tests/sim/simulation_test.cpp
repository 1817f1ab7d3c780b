// Tests for sim/src/simulation.cpp
//
// World placement, determinism, the ground-truth state, the errors a run
// stops with, and the mount sites of the platforms.
#include "gauntlet/sim/simulation.h"

#include <cmath>
#include <complex>
#include <cstring>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gauntlet/core/error.h"
#include "gauntlet/core/frames.h"
#include "gauntlet/core/time.h"
#include "gauntlet/sim/route.h"
#include "gauntlet/sim/world_info.h"

namespace gauntlet::sim {
namespace {

using ::testing::AnyOf;
using ::testing::HasSubstr;

const std::vector<std::string> kPlatforms = {"ugv", "quadrotor", "quadruped", "handheld"};

std::string PlatformName(const ::testing::TestParamInfo<std::string>& platform) {
  return platform.param;
}

NamedRoute WorldRoute(const std::string& world, const std::string& name) {
  for (const NamedRoute& route : LoadWorldInfo(world).routes) {
    if (route.name == name) return route;
  }
  ADD_FAILURE() << "world '" << world << "' has no route '" << name << "'";
  return {};
}

// A platform on one of a world's routes.
SimulationConfig RouteConfig(const std::string& world, const std::string& platform, const std::string& route_name) {
  const NamedRoute route = WorldRoute(world, route_name);
  SimulationConfig config;
  config.world = world;
  config.platform = platform;
  config.route = route.points;
  config.route_closed = route.closed;
  return config;
}

// A platform on one of calibration_box's routes.
SimulationConfig BoxConfig(const std::string& platform, const std::string& route_name) {
  return RouteConfig("calibration_box", platform, route_name);
}

std::vector<SimSample> Record(const SimulationConfig& config, double seconds) {
  Simulation sim(config);
  const auto steps = std::llround(seconds / ToSeconds(sim.step_ns()));
  std::vector<SimSample> samples;
  samples.reserve(static_cast<std::size_t>(steps));
  for (long long k = 0; k < steps; ++k) samples.push_back(sim.Step());
  return samples;
}

// The message of the InputError that constructing a Simulation throws, or "".
std::string ConstructionError(const SimulationConfig& config) {
  try {
    Simulation sim(config);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError";
  return "";
}

// The number that follows "at t = " in a message, s (NaN when absent).
double TimeInMessage(const std::string& message) {
  const std::string key = "at t = ";
  const std::size_t at = message.find(key);
  if (at == std::string::npos) return std::nan("");
  return std::stod(message.substr(at + key.size()));
}

// --- World placement ----------------------------------------------------

// The same platform and route in a world placed by X_WA follow the same
// trajectory, moved by X_WA. Gravity is along world z and the placement is a
// yaw, so the physics is the same up to floating point: at x ≈ 1000 m one ulp
// of a coordinate is 1.1e-13 m, and without contacts the closed loop damps
// rounding rather than amplifying it. Measured after 4000 steps (1 s settle
// + 3 s): 1.9e-12 m, 5.9e-13 rad, 8.4e-12 m/s, 3.3e-12 rad/s. Bounds
// 1e-9 m and rad (1e-8 for rates), 500x the measured values and still
// millions of times below what a wrong frame (a misplaced route, gravity
// in the asset frame) would give.
class WorldPlacementTest : public ::testing::TestWithParam<std::string> {};

TEST_P(WorldPlacementTest, PlacedWorldGivesTheSameTrajectoryMovedByThePlacement) {
  const SimulationConfig original = BoxConfig(GetParam(), "circle");
  const Pose X_WA = MakePose(RotZ(0.5 * std::numbers::pi), Eigen::Vector3d(1000.0, 0.0, 0.0));
  SimulationConfig placed = original;
  placed.X_WA = X_WA;
  for (RoutePoint& point : placed.route) point.p_W = X_WA * point.p_W;

  const std::vector<SimSample> a = Record(original, 3.0);
  const std::vector<SimSample> b = Record(placed, 3.0);
  ASSERT_EQ(a.size(), b.size());
  // The run must actually move: the circle route is 2 m from the centre at 1 m/s.
  ASSERT_GT((a.back().truth.X_WB.translation() - a.front().truth.X_WB.translation()).norm(), 1.0);
  double worst_p = 0.0, worst_R = 0.0, worst_v = 0.0, worst_w = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    const Pose expected = X_WA * a[k].truth.X_WB;
    worst_p = std::max(worst_p, (expected.translation() - b[k].truth.X_WB.translation()).norm());
    const Eigen::Matrix3d R_error = expected.linear().transpose() * b[k].truth.X_WB.linear();
    worst_R = std::max(worst_R, LogSO3(R_error).norm());
    worst_v = std::max(worst_v, (X_WA.linear() * a[k].truth.v_WB_W - b[k].truth.v_WB_W).norm());
    worst_w = std::max(worst_w, (a[k].truth.w_WB_B - b[k].truth.w_WB_B).norm());
  }
  EXPECT_LE(worst_p, 1e-9);
  EXPECT_LE(worst_R, 1e-9);
  EXPECT_LE(worst_v, 1e-8);
  EXPECT_LE(worst_w, 1e-8);
}

INSTANTIATE_TEST_SUITE_P(ContactFreePlatforms, WorldPlacementTest,
                         ::testing::Values("quadrotor", "handheld"), PlatformName);

// --- Determinism -------------------------------------------------------

// Two simulations of the same config, stepped alternately so that any state
// shared between instances would show, give bit-identical samples.
class DeterminismTest : public ::testing::TestWithParam<std::string> {};

bool SameBits(const double* a, const double* b, std::size_t n) {
  return std::memcmp(a, b, n * sizeof(double)) == 0;
}

TEST_P(DeterminismTest, SameConfigGivesBitIdenticalSamples) {
  const SimulationConfig config = BoxConfig(GetParam(), "circle");
  Simulation first(config);
  Simulation second(config);
  for (int k = 0; k < 2000; ++k) {
    const SimSample a = first.Step();
    const SimSample b = second.Step();
    ASSERT_EQ(a.truth.t, b.truth.t);
    ASSERT_TRUE(SameBits(a.truth.X_WB.matrix().data(), b.truth.X_WB.matrix().data(), 16))
        << "step " << k;
    ASSERT_TRUE(SameBits(a.truth.v_WB_W.data(), b.truth.v_WB_W.data(), 3)) << "step " << k;
    ASSERT_TRUE(SameBits(a.truth.w_WB_B.data(), b.truth.w_WB_B.data(), 3)) << "step " << k;
    ASSERT_TRUE(SameBits(a.w_WI_I.data(), b.w_WI_I.data(), 3)) << "step " << k;
    ASSERT_TRUE(SameBits(a.f_I.data(), b.f_I.data(), 3)) << "step " << k;
  }
  EXPECT_EQ(first.mjcf(), second.mjcf());
}

INSTANTIATE_TEST_SUITE_P(AllPlatforms, DeterminismTest, ::testing::ValuesIn(kPlatforms), PlatformName);

// --- Ground truth --------------------------------------------------------

// The truth state is that of the body frame B: with MuJoCo's semi-implicit
// Euler step, q[k] = q[k-1] ⊕ v[k] dt, so the velocity of the body origin is
// (p[k] - p[k-1]) / dt and the body rate Log(R[k-1]ᵀ R[k]) / dt, exactly up
// to rounding (measured below 2.5e-13 m/s and 1e-12 rad/s; bound 1e-9).
class TruthStateTest : public ::testing::TestWithParam<std::string> {};

TEST_P(TruthStateTest, VelocitiesAreThoseOfTheBodyFrame) {
  const std::vector<SimSample> s = Record(BoxConfig(GetParam(), "circle"), 3.0);
  const double dt = 1e-3;  // the default physics rate, 1 kHz
  double worst_v = 0.0, worst_w = 0.0;
  for (std::size_t k = 1; k < s.size(); ++k) {
    const Pose& X0 = s[k - 1].truth.X_WB;
    const Pose& X1 = s[k].truth.X_WB;
    const Eigen::Vector3d v_fd = (X1.translation() - X0.translation()) / dt;
    const Eigen::Vector3d w_fd = LogSO3(X0.linear().transpose() * X1.linear()) / dt;
    worst_v = std::max(worst_v, (s[k].truth.v_WB_W - v_fd).norm());
    worst_w = std::max(worst_w, (s[k].truth.w_WB_B - w_fd).norm());
  }
  EXPECT_LE(worst_v, 1e-9) << "v_WB_W is not the velocity of the body origin";
  EXPECT_LE(worst_w, 1e-9) << "w_WB_B is not the body rate in the body frame";
}

INSTANTIATE_TEST_SUITE_P(AllPlatforms, TruthStateTest, ::testing::ValuesIn(kPlatforms), PlatformName);

// --- Errors ------------------------------------------------------------

// The physics model leaves out the office's walls and furniture far from a
// short route, but keeps what the platform can touch: the calibration room
// (every wall within reach of its centre line) keeps all its geoms.
TEST(PhysicsModelTest, LeavesOutOnlyWhatThePlatformCannotReach) {
  const auto count_geoms = [](const std::string& mjcf) {
    int n = 0;
    for (std::size_t p = mjcf.find("<geom"); p != std::string::npos; p = mjcf.find("<geom", p + 1)) ++n;
    return n;
  };
  const WorldInfo office = LoadWorldInfo("office");
  SimulationConfig config;
  config.world = "office";
  config.platform = "ugv";
  for (const auto& r : office.routes) {
    if (r.name == "short_loop") {
      config.route = r.points;
      config.route_closed = r.closed;
    }
  }
  ASSERT_FALSE(config.route.empty());
  const Simulation office_sim(config);
  EXPECT_LT(office_sim.physics_geom_count(), count_geoms(office_sim.mjcf()) / 2);
  EXPECT_GT(office_sim.physics_geom_count(), 10);

  config.world = "calibration_box";
  config.route = {{{-3.5, 0, 0}, 1.0, 0}, {{3.5, 0, 0}, 1.0, 0}};
  config.route_closed = false;
  const Simulation box_sim(config);
  EXPECT_EQ(box_sim.physics_geom_count(), count_geoms(box_sim.mjcf()));
}

TEST(SimulationErrorTest, UnknownWorldListsTheValidWorlds) {
  SimulationConfig config = BoxConfig("ugv", "center_hold");
  config.world = "atlantis";
  const std::string message = ConstructionError(config);
  EXPECT_THAT(message, HasSubstr("atlantis"));
  for (const std::string& world : WorldNames()) EXPECT_THAT(message, HasSubstr(world));
}

TEST(SimulationErrorTest, UnknownPlatformListsTheValidPlatforms) {
  SimulationConfig config = BoxConfig("ugv", "center_hold");
  config.platform = "hovercraft";
  const std::string message = ConstructionError(config);
  EXPECT_THAT(message, HasSubstr("hovercraft"));
  for (const std::string& platform : PlatformNames()) EXPECT_THAT(message, HasSubstr(platform));
}

TEST(SimulationErrorTest, EmptyRouteIsRejected) {
  SimulationConfig config = BoxConfig("ugv", "center_hold");
  config.route.clear();
  EXPECT_THAT(ConstructionError(config), HasSubstr("route"));
}

TEST(SimulationErrorTest, PhysicsRateMustGiveAWholeNumberOfNanoseconds) {
  SimulationConfig config = BoxConfig("ugv", "center_hold");
  config.physics_rate_hz = 3000.0;  // 333333.33 ns
  EXPECT_THAT(ConstructionError(config), HasSubstr("physics_rate_hz"));
}

// Steps until the simulation throws a RunError (returned with the time of
// the last completed step) or `seconds` have passed (message "").
struct RunStop {
  std::string message;
  double last_step_s = 0.0;
  Eigen::Vector3d last_position = Eigen::Vector3d::Zero();
};

RunStop StepUntilError(const SimulationConfig& config, double seconds) {
  Simulation sim(config);
  RunStop stop;
  const auto steps = std::llround(seconds / ToSeconds(sim.step_ns()));
  try {
    for (long long k = 0; k < steps; ++k) {
      const SimSample sample = sim.Step();
      stop.last_step_s = ToSeconds(sample.truth.t);
      stop.last_position = sample.truth.X_WB.translation();
    }
  } catch (const RunError& e) {
    stop.message = e.what();
  }
  return stop;
}

// open_field's bounds end at x = 120 m, its ground at 125 m: a quadrotor
// flown from 116 m to 124 m leaves the bounds over open ground.
TEST(SimulationErrorTest, LeavingTheWorldsBoundsStopsTheRunWithTheTime) {
  SimulationConfig config;
  config.world = "open_field";
  config.platform = "quadrotor";
  config.route = {{{116.0, 0.0, 0.0}, 2.0, 0.0}, {{124.0, 0.0, 0.0}, 2.0, 0.0}};
  const RunStop stop = StepUntilError(config, 10.0);
  ASSERT_FALSE(stop.message.empty()) << "no RunError; last position " << stop.last_position.transpose();
  EXPECT_THAT(stop.message, HasSubstr("the quadrotor left the bounds of world 'open_field'"));
  // The step that crossed x = 120 m is the one after the last completed step.
  EXPECT_LE(stop.last_position.x(), 120.0);
  EXPECT_NEAR(TimeInMessage(stop.message), stop.last_step_s + 1e-3, 1e-9) << stop.message;
}

// calibration_box's east wall has its inner face at x = 5 m: a ugv sent
// from the centre to x = 8 m drives into it (its front touches at x = 4.7 m
// after about 6 s) and must stop the run rather than push against the wall.
TEST(SimulationErrorTest, RunningIntoAWallStopsTheRunWithTheTime) {
  SimulationConfig config;
  config.world = "calibration_box";
  config.platform = "ugv";
  config.route = {{{0.0, 0.0, 0.0}, 1.0, 0.0}, {{8.0, 0.0, 0.0}, 1.0, 0.0}};
  const RunStop stop = StepUntilError(config, 20.0);
  ASSERT_FALSE(stop.message.empty()) << "no RunError within 20 s; the ugv stands at "
                                     << stop.last_position.transpose();
  EXPECT_THAT(stop.message, HasSubstr("the ugv"));
  EXPECT_THAT(stop.message, AnyOf(HasSubstr("cannot track the route"), HasSubstr("left the bounds")));
  EXPECT_NEAR(TimeInMessage(stop.message), stop.last_step_s + 1e-3, 1e-9) << stop.message;
}

// --- Mounts ------------------------------------------------------------

// The pos attribute of <site name="NAME" ...> in a platform file, m.
Eigen::Vector3d SitePositionInFile(const std::string& platform, const std::string& site) {
  const std::string path = SourceRoot() + "/assets/platforms/" + platform + ".xml";
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string xml = text.str();
  const std::size_t tag = xml.find("<site name=\"" + site + "\"");
  if (tag == std::string::npos) {
    ADD_FAILURE() << path << " has no site " << site;
    return Eigen::Vector3d::Zero();
  }
  const std::string element = xml.substr(tag, xml.find('>', tag) - tag);
  EXPECT_THAT(element, ::testing::Not(AnyOf(HasSubstr("quat="), HasSubstr("euler="),
                                              HasSubstr("axisangle="), HasSubstr("xyaxes="),
                                              HasSubstr("zaxis="))))
      << "the test expects sites without orientation: " << element;
  const std::size_t pos = element.find("pos=\"");
  if (pos == std::string::npos) return Eigen::Vector3d::Zero();
  std::istringstream values(element.substr(pos + 5));
  Eigen::Vector3d p;
  values >> p.x() >> p.y() >> p.z();
  return p;
}

class MountTest : public ::testing::TestWithParam<std::string> {};

TEST_P(MountTest, MountsAreTheSitesOfThePlatformFile) {
  const Simulation sim(BoxConfig(GetParam(), "center_hold"));
  for (const std::string site : {"lidar0", "cam0"}) {
    const Pose X_BS = sim.MountInBody(site);
    const Eigen::Vector3d in_file = SitePositionInFile(GetParam(), site);
    EXPECT_LE((X_BS.translation() - in_file).norm(), 1e-12)
        << site << " at " << X_BS.translation().transpose() << ", file " << in_file.transpose();
    EXPECT_TRUE(X_BS.linear().isIdentity(1e-15)) << site;
  }
  // Without an override the IMU is the file's imu site.
  EXPECT_LE((sim.X_BI().translation() - SitePositionInFile(GetParam(), "imu")).norm(), 1e-12);
}

INSTANTIATE_TEST_SUITE_P(AllPlatforms, MountTest, ::testing::ValuesIn(kPlatforms), PlatformName);

TEST(MountErrorTest, UnknownMountIsAnInputErrorNamingMountAndPlatform) {
  const Simulation sim(BoxConfig("ugv", "center_hold"));
  try {
    sim.MountInBody("periscope");
    ADD_FAILURE() << "no InputError";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("periscope"));
    EXPECT_THAT(e.what(), HasSubstr("ugv"));
  }
}

}  // namespace
}  // namespace gauntlet::sim

namespace gauntlet::sim {
namespace {

// --- atv -----------------------------------------------------------------

// The atv on the outdoor trail: it starts at rest on the south straight
// (y = -100 m, heading +x) and must reach the route's 15 m/s there, hold the
// line, and sit on its sprung wheels at the platform's nominal height. The
// reference accelerates at 2 m/s², so 15 m/s is reached after 7.5 s and
// held from about 10 s until the east turn at x = 300 m (after ~40 s).
// Chassis centre at rest: 0.33 m wheel radius + 0.22 m hub offset − the
// spring sag, 300 kg sprung over four 35 kN/m springs: 0.55 − 0.021 m.
constexpr double kAtvSettledHeight = 0.55 - 300.0 * 9.81 / (4.0 * 35000.0);

// The ugv's rolling vibration (sim/src/drivers.cpp): along the corridor at
// the route's 1.5 m/s, the vertical specific force the IMU measures
// (f_I + f_mount_I) carries a
// sinusoid at the tread's lug frequency N v / (2π r) = 8 v / (0.2 π) Hz,
// 19.1 Hz at 1.5 m/s, of amplitude k v = 0.5 v m/s² (the four wheels roll
// in phase on a straight). The peak of the spectrum over 2 s of steady
// driving is found by a fine DFT scan; 0.3 Hz covers a 2 % speed error, and
// 10 % on the amplitude covers the wheels' small slip. Held at rest (the
// calibration box's center_hold) there is none: the specific force stays
// gravity's to 0.01 m/s².
TEST(UgvTest, RollingVibrationIsAtTheLugFrequencyWithAnAmplitudeOfKTimesTheSpeed) {
  const SimulationConfig config = RouteConfig("long_corridor", "ugv", "traverse");
  const std::vector<SimSample> s = Record(config, 10.0);
  std::vector<double> rest, moving, speeds;
  for (const SimSample& x : Record(BoxConfig("ugv", "center_hold"), 2.0)) rest.push_back((x.f_I + x.f_mount_I).z());
  for (const SimSample& x : s) {
    const double t = ToSeconds(x.truth.t);
    if (t >= 8.0) {
      moving.push_back((x.f_I + x.f_mount_I).z());
      speeds.push_back(x.truth.v_WB_W.norm());
    }
  }
  const auto mean = [](const std::vector<double>& v) {
    double m = 0.0;
    for (double x : v) m += x;
    return m / static_cast<double>(v.size());
  };
  double rest_spread = 0.0;
  for (double z : rest) rest_spread = std::max(rest_spread, std::abs(z - mean(rest)));
  EXPECT_LT(rest_spread, 0.01);
  const double v = mean(speeds);
  ASSERT_NEAR(v, 1.5, 0.1);
  const double dt = ToSeconds(s[1].truth.t - s[0].truth.t);
  const double m = mean(moving);
  double best_f = 0.0, best_amplitude = 0.0;
  for (double f = 5.0; f <= 60.0; f += 0.02) {
    std::complex<double> sum = 0.0;
    for (std::size_t k = 0; k < moving.size(); ++k) {
      sum += (moving[k] - m) * std::polar(1.0, -2.0 * std::numbers::pi * f * dt * static_cast<double>(k));
    }
    const double amplitude = 2.0 * std::abs(sum) / static_cast<double>(moving.size());
    if (amplitude > best_amplitude) {
      best_amplitude = amplitude;
      best_f = f;
    }
  }
  EXPECT_NEAR(best_f, 8.0 * v / (2.0 * std::numbers::pi * 0.1), 0.3);
  EXPECT_NEAR(best_amplitude, 0.5 * v, 0.05 * v);
}

TEST(AtvTest, ReachesFifteenMetresPerSecondOnTheTrailAndHoldsTheLine) {
  const SimulationConfig config = RouteConfig("outdoor_trail", "atv", "trail");
  const std::vector<SimSample> s = Record(config, 30.0);
  double min_speed = 1e9, max_speed = 0.0, worst_lateral = 0.0, worst_height = 0.0;
  for (const SimSample& x : s) {
    const double t = ToSeconds(x.truth.t);
    if (t < 15.0) continue;
    const double v = x.truth.v_WB_W.norm();
    min_speed = std::min(min_speed, v);
    max_speed = std::max(max_speed, v);
    worst_lateral = std::max(worst_lateral, std::abs(x.truth.X_WB.translation().y() + 100.0));
    worst_height = std::max(worst_height, std::abs(x.truth.X_WB.translation().z() - kAtvSettledHeight));
  }
  // Speed within 0.5 m/s of the route's, the track within 0.2 m of the line
  // (pure pursuit on a straight converges), the chassis within 2 cm of its
  // settled height (the springs carry a constant load on flat ground).
  EXPECT_GT(min_speed, 14.5);
  EXPECT_LT(max_speed, 15.5);
  EXPECT_LT(worst_lateral, 0.2);
  EXPECT_LT(worst_height, 0.02);
}

TEST(AtvTest, IsDeterministic) {
  const SimulationConfig config = RouteConfig("outdoor_trail", "atv", "trail");
  Simulation first(config), second(config);
  for (int k = 0; k < 3000; ++k) {
    const SimSample a = first.Step(), b = second.Step();
    ASSERT_EQ(std::memcmp(a.f_I.data(), b.f_I.data(), 3 * sizeof(double)), 0) << "step " << k;
    ASSERT_EQ(std::memcmp(a.w_WI_I.data(), b.w_WI_I.data(), 3 * sizeof(double)), 0) << "step " << k;
  }
}

}  // namespace
}  // namespace gauntlet::sim
