// Tests for harness/src/scenario_loader.cpp
//
// Scenarios are written inline; the catalog is filled by hand, so every name
// the loader validates against is visible here. Error tests check the whole
// message, including the 1-based line and column of the offending value.
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <variant>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "gauntlet/core/error.h"
#include "gauntlet/eval/engine_metrics.h"
#include "gauntlet/harness/catalog.h"
#include "gauntlet/harness/scenario_loader.h"

namespace gauntlet::harness {
namespace {

using ::testing::HasSubstr;

Waypoint Point(double x, double y, double z, double speed_mps, double dwell_s = 0.0) {
  Waypoint w;
  w.p_W = Eigen::Vector3d(x, y, z);
  w.speed_mps = speed_mps;
  w.dwell_s = dwell_s;
  return w;
}

Catalog TestCatalog() {
  Catalog c;
  WorldInfo office;
  office.zones = {"corridor", "lobby"};
  RouteInfo office_loop;
  office_loop.platforms = {"wheeled"};
  office_loop.closed = true;
  office_loop.waypoints = {Point(1, 0, 0, 1.0), Point(5, 0, 0, 1.0, 2.0), Point(5, 5, 0.5, 0.5)};
  office.routes["office_loop"] = office_loop;
  RouteInfo hall;  // every platform
  hall.waypoints = {Point(0, 0, 0, 1.0), Point(10, 0, 0, 1.0)};
  office.routes["hall"] = hall;
  c.worlds["office"] = office;
  c.worlds["calibration_box"] = WorldInfo{};
  c.worlds["tunnel"] = WorldInfo{{"portal"}, {}, {}};
  c.platforms = {"wheeled", "quadruped", "drone"};

  sensors::ImuNoiseParams adis;  // DESIGN §3 table
  adis.gyro_noise_density = 1.6968e-4;
  adis.gyro_random_walk = 1.9393e-5;
  adis.accel_noise_density = 2.0e-3;
  adis.accel_random_walk = 3.0e-3;
  c.imu_presets["adis16448"] = adis;
  sensors::ImuNoiseParams d435i;
  d435i.gyro_noise_density = 1.52e-4;
  d435i.gyro_random_walk = 2.66e-6;
  d435i.accel_noise_density = 6.3e-3;
  d435i.accel_random_walk = 1.17e-4;
  c.imu_presets["d435i"] = d435i;

  c.estimator_types = {
      {"imu_dead_reckoning", "integrates the IMU", {}},
      {"super_odometry",
       "hierarchical adaptive fusion",
       {{"gamma_threshold", 0.1, 0.0, 1.0, "per-axis LiDAR confidence below which a prior helps"},
        {"use_vision", true, 0.0, 0.0, "run the visual engine"},
        {"mode", std::string("full"), 0.0, 0.0, "engine set"}}},
      {"lio", "LiDAR-inertial without adaptation", {{"max_iterations", 15.0, 1.0, 100.0, ""}}},
  };
  c.degradation_types = {
      {"smoke",
       "a smoke volume",
       {{"extinction_per_m", std::nullopt, 0.0, 20.0, "1/m", "extinction coefficient"},
        {"radius_m", 3.0, 0.1, 100.0, "m", "volume radius"}}},
      {"darkness", "lights dimmed", {{"light_level", 0.05, 0.0, 1.0, "", "fraction of nominal"}}},
  };
  c.metrics = {"ate_rmse_m", "rpe_trans_m", "drift_pct", "robustness_auc_p"};
  return c;
}

// Required fields only, one per line: line N holds the field named in the
// comment, so error tests can append lines from 7 on.
constexpr const char* kMinimal =
    "gauntlet: 1\n"          // 1
    "name: minimal\n"        // 2
    "duration_s: 30\n"       // 3
    "world: office\n"        // 4
    "platform: wheeled\n"    // 5
    "route: office_loop\n";  // 6

constexpr const char* kFull = R"(gauntlet: 1
name: smoke-corridor_2
description: Smoke fills the corridor, then the lights go out.
seed: 42
seeds: 5
duration_s: 60
physics_rate_hz: 2000
world: {name: office, offset_m: [10, -5, 0.5], yaw_deg: 30}
platform: quadruped
route: {type: loop, center: [2, 3, 0], radius_m: 4, speed_mps: 0.8, laps: 2, heading_deg: 90}
sensors:
  imu:
    name: imu_main
    preset: d435i
    rate_hz: 400
    gyro_noise_density: 2.0e-4
    bandwidth_hz: 100
estimators:
  - name: so
    type: super_odometry
    params: {gamma_threshold: 0.25, mode: lidar_only}
  - name: dr
    type: imu_dead_reckoning
degradations:
  - {type: smoke, name: smoke_in, from_s: 10, to_s: 30, extinction_per_m: 2.5}
  - {type: darkness, from_s: 35, to_s: 50}
expect:
  - {metric: ate_rmse_m, estimator: so, max: 0.5}
  - {metric: drift_pct, estimator: so, max: 2, window: {during: smoke_in}, stat: p90}
  - {metric: rpe_trans_m, estimator: so, max: 0.5, max_ratio_to: dr, window: {in_zone: corridor}}
  - metric: robustness_auc_p
    min: 0.8
    stat: pass_rate
    min_rate: 0.6
    window: {from_s: 5, to_s: 55}
)";

Scenario Parse(const std::string& text, const LoadOptions& options = {}) {
  return ParseScenario(text, "s.yaml", TestCatalog(), options);
}

// The message of the InputError the text raises, or "no error".
std::string ErrorOf(const std::string& text, const LoadOptions& options = {}) {
  try {
    Parse(text, options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

// Every field but the source locations (and the file label).
void ExpectSameScenario(const Scenario& a, const Scenario& b) {
  EXPECT_EQ(a.name, b.name);
  EXPECT_EQ(a.description, b.description);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.seeds, b.seeds);
  EXPECT_EQ(a.duration_s, b.duration_s);
  EXPECT_EQ(a.physics_rate_hz, b.physics_rate_hz);
  EXPECT_EQ(a.world.name, b.world.name);
  EXPECT_EQ(a.world.offset_m, b.world.offset_m);
  EXPECT_EQ(a.world.yaw_deg, b.world.yaw_deg);
  EXPECT_EQ(a.platform, b.platform);

  const RouteSpec& ra = a.route;
  const RouteSpec& rb = b.route;
  EXPECT_EQ(ra.kind, rb.kind);
  EXPECT_EQ(ra.name, rb.name);
  EXPECT_EQ(ra.start_m, rb.start_m);
  EXPECT_EQ(ra.heading_deg, rb.heading_deg);
  EXPECT_EQ(ra.radius_m, rb.radius_m);
  EXPECT_EQ(ra.length_m, rb.length_m);
  EXPECT_EQ(ra.speed_mps, rb.speed_mps);
  EXPECT_EQ(ra.laps, rb.laps);
  EXPECT_EQ(ra.stop_every_m, rb.stop_every_m);
  EXPECT_EQ(ra.stop_s, rb.stop_s);
  EXPECT_EQ(ra.steps, rb.steps);
  EXPECT_EQ(ra.step_rise_m, rb.step_rise_m);
  EXPECT_EQ(ra.step_run_m, rb.step_run_m);
  EXPECT_EQ(ra.closed, rb.closed);
  ASSERT_EQ(ra.waypoints.size(), rb.waypoints.size());
  for (std::size_t i = 0; i < ra.waypoints.size(); ++i) {
    EXPECT_EQ(ra.waypoints[i].p_W, rb.waypoints[i].p_W) << "waypoint " << i;
    EXPECT_EQ(ra.waypoints[i].speed_mps, rb.waypoints[i].speed_mps) << "waypoint " << i;
    EXPECT_EQ(ra.waypoints[i].dwell_s, rb.waypoints[i].dwell_s) << "waypoint " << i;
  }

  const sensors::ImuConfig& ia = a.sensors.imu;
  const sensors::ImuConfig& ib = b.sensors.imu;
  EXPECT_EQ(ia.name, ib.name);
  EXPECT_EQ(ia.preset, ib.preset);
  EXPECT_EQ(ia.rate_hz, ib.rate_hz);
  EXPECT_EQ(ia.noise.gyro_noise_density, ib.noise.gyro_noise_density);
  EXPECT_EQ(ia.noise.gyro_random_walk, ib.noise.gyro_random_walk);
  EXPECT_EQ(ia.noise.accel_noise_density, ib.noise.accel_noise_density);
  EXPECT_EQ(ia.noise.accel_random_walk, ib.noise.accel_random_walk);
  EXPECT_EQ(ia.noise.gyro_bias_tau_s, ib.noise.gyro_bias_tau_s);
  EXPECT_EQ(ia.noise.accel_bias_tau_s, ib.noise.accel_bias_tau_s);
  EXPECT_EQ(ia.noise.gyro_turn_on_bias, ib.noise.gyro_turn_on_bias);
  EXPECT_EQ(ia.noise.accel_turn_on_bias, ib.noise.accel_turn_on_bias);
  EXPECT_EQ(ia.noise.gyro_scale_error, ib.noise.gyro_scale_error);
  EXPECT_EQ(ia.noise.accel_scale_error, ib.noise.accel_scale_error);
  EXPECT_EQ(ia.noise.misalignment, ib.noise.misalignment);
  EXPECT_EQ(ia.noise.gyro_g_sensitivity, ib.noise.gyro_g_sensitivity);
  EXPECT_EQ(ia.noise.gyro_saturation, ib.noise.gyro_saturation);
  EXPECT_EQ(ia.noise.accel_saturation, ib.noise.accel_saturation);
  EXPECT_EQ(ia.noise.gyro_quantization, ib.noise.gyro_quantization);
  EXPECT_EQ(ia.noise.accel_quantization, ib.noise.accel_quantization);
  EXPECT_EQ(ia.noise.bandwidth_hz, ib.noise.bandwidth_hz);
  EXPECT_EQ(ia.noise.clock_jitter_s, ib.noise.clock_jitter_s);

  ASSERT_EQ(a.estimators.size(), b.estimators.size());
  for (std::size_t i = 0; i < a.estimators.size(); ++i) {
    EXPECT_EQ(a.estimators[i].name, b.estimators[i].name);
    EXPECT_EQ(a.estimators[i].type, b.estimators[i].type);
    EXPECT_EQ(a.estimators[i].params, b.estimators[i].params);
  }
  ASSERT_EQ(a.degradations.size(), b.degradations.size());
  for (std::size_t i = 0; i < a.degradations.size(); ++i) {
    EXPECT_EQ(a.degradations[i].type, b.degradations[i].type);
    EXPECT_EQ(a.degradations[i].name, b.degradations[i].name);
    EXPECT_EQ(a.degradations[i].from_s, b.degradations[i].from_s);
    EXPECT_EQ(a.degradations[i].to_s, b.degradations[i].to_s);
    EXPECT_EQ(a.degradations[i].params, b.degradations[i].params);
    EXPECT_EQ(a.degradations[i].vectors, b.degradations[i].vectors);
    EXPECT_EQ(a.degradations[i].choices, b.degradations[i].choices);
  }
  ASSERT_EQ(a.sensors.lidars.size(), b.sensors.lidars.size());
  for (std::size_t i = 0; i < a.sensors.lidars.size(); ++i) {
    const sensors::LidarConfig& la = a.sensors.lidars[i];
    const sensors::LidarConfig& lb = b.sensors.lidars[i];
    EXPECT_EQ(la.name, lb.name);
    EXPECT_EQ(la.preset, lb.preset);
    EXPECT_EQ(la.mount, lb.mount);
    EXPECT_EQ(la.rate_hz, lb.rate_hz);
    EXPECT_EQ(la.elevations_deg, lb.elevations_deg);
    EXPECT_EQ(la.columns, lb.columns);
    EXPECT_EQ(la.return_mode, lb.return_mode);
    EXPECT_EQ(la.reflectivity, lb.reflectivity);
    EXPECT_EQ(la.max_range_m, lb.max_range_m);
    EXPECT_EQ(la.intensity_scale, lb.intensity_scale);
  }
  ASSERT_EQ(a.expect.size(), b.expect.size());
  for (std::size_t i = 0; i < a.expect.size(); ++i) {
    const eval::Assertion& ea = a.expect[i];
    const eval::Assertion& eb = b.expect[i];
    EXPECT_EQ(ea.metric, eb.metric);
    EXPECT_EQ(ea.estimator, eb.estimator);
    EXPECT_EQ(ea.max, eb.max);
    EXPECT_EQ(ea.min, eb.min);
    EXPECT_EQ(ea.window.kind, eb.window.kind);
    EXPECT_EQ(ea.window.from_s, eb.window.from_s);
    EXPECT_EQ(ea.window.to_s, eb.window.to_s);
    EXPECT_EQ(ea.window.name, eb.window.name);
    EXPECT_EQ(ea.stat, eb.stat);
    EXPECT_EQ(ea.max_ratio_to, eb.max_ratio_to);
    EXPECT_EQ(ea.min_rate, eb.min_rate);
  }
}

// ---------------------------------------------------------------------------
// Valid scenarios.

TEST(ScenarioLoaderTest, MinimalScenarioGetsEveryDefault) {
  const Scenario s = Parse(kMinimal);
  EXPECT_EQ(s.file, "s.yaml");
  EXPECT_EQ(s.name, "minimal");
  EXPECT_EQ(s.description, "");
  EXPECT_EQ(s.seed, 1u);
  EXPECT_EQ(s.seeds, 1);
  EXPECT_EQ(s.duration_s, 30.0);
  EXPECT_EQ(s.physics_rate_hz, 1000.0);
  EXPECT_EQ(s.world.name, "office");
  EXPECT_EQ(s.world.offset_m, Eigen::Vector3d::Zero());
  EXPECT_EQ(s.world.yaw_deg, 0.0);
  EXPECT_EQ(s.platform, "wheeled");

  EXPECT_EQ(s.route.kind, RouteSpec::Kind::kNamed);
  EXPECT_EQ(s.route.name, "office_loop");
  EXPECT_TRUE(s.route.closed);              // from the catalog
  ASSERT_EQ(s.route.waypoints.size(), 3u);  // copied from the catalog, no placement
  EXPECT_EQ(s.route.waypoints[1].p_W, Eigen::Vector3d(5, 0, 0));
  EXPECT_EQ(s.route.waypoints[1].dwell_s, 2.0);
  EXPECT_EQ(s.route.waypoints[2].speed_mps, 0.5);

  EXPECT_EQ(s.sensors.imu.name, "imu0");
  EXPECT_EQ(s.sensors.imu.preset, "adis16448");
  EXPECT_EQ(s.sensors.imu.rate_hz, 200.0);
  EXPECT_EQ(s.sensors.imu.noise.gyro_noise_density, 1.6968e-4);
  EXPECT_EQ(s.sensors.imu.noise.accel_random_walk, 3.0e-3);
  EXPECT_EQ(s.sensors.imu.noise.bandwidth_hz, 0.0);

  ASSERT_EQ(s.estimators.size(), 1u);
  EXPECT_EQ(s.estimators[0].name, "dr");
  EXPECT_EQ(s.estimators[0].type, "imu_dead_reckoning");
  EXPECT_TRUE(s.estimators[0].params.empty());
  EXPECT_TRUE(s.degradations.empty());
  EXPECT_TRUE(s.expect.empty());
}

TEST(ScenarioLoaderTest, FullScenarioReadsEveryField) {
  const Scenario s = Parse(kFull);
  EXPECT_EQ(s.name, "smoke-corridor_2");
  EXPECT_EQ(s.description, "Smoke fills the corridor, then the lights go out.");
  EXPECT_EQ(s.seed, 42u);
  EXPECT_EQ(s.seeds, 5);
  EXPECT_EQ(s.duration_s, 60.0);
  EXPECT_EQ(s.physics_rate_hz, 2000.0);
  EXPECT_EQ(s.world.name, "office");
  EXPECT_EQ(s.world.offset_m, Eigen::Vector3d(10, -5, 0.5));
  EXPECT_EQ(s.world.yaw_deg, 30.0);
  EXPECT_EQ(s.platform, "quadruped");

  EXPECT_EQ(s.route.kind, RouteSpec::Kind::kLoop);
  EXPECT_EQ(s.route.start_m, Eigen::Vector3d(2, 3, 0));
  EXPECT_EQ(s.route.radius_m, 4.0);
  EXPECT_EQ(s.route.speed_mps, 0.8);
  EXPECT_EQ(s.route.laps, 2);
  EXPECT_EQ(s.route.heading_deg, 90.0);
  EXPECT_FALSE(s.route.waypoints.empty());

  const sensors::ImuConfig& imu = s.sensors.imu;
  EXPECT_EQ(imu.name, "imu_main");
  EXPECT_EQ(imu.preset, "d435i");
  EXPECT_EQ(imu.rate_hz, 400.0);
  EXPECT_EQ(imu.noise.gyro_noise_density, 2.0e-4);  // overridden
  EXPECT_EQ(imu.noise.gyro_random_walk, 2.66e-6);   // from the preset
  EXPECT_EQ(imu.noise.accel_noise_density, 6.3e-3);
  EXPECT_EQ(imu.noise.bandwidth_hz, 100.0);

  ASSERT_EQ(s.estimators.size(), 2u);
  EXPECT_EQ(s.estimators[0].name, "so");
  EXPECT_EQ(s.estimators[0].type, "super_odometry");
  const estimator::ParamMap& p = s.estimators[0].params;
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(std::get<double>(p.at("gamma_threshold")), 0.25);
  EXPECT_EQ(std::get<bool>(p.at("use_vision")), true);  // default
  EXPECT_EQ(std::get<std::string>(p.at("mode")), "lidar_only");
  EXPECT_EQ(s.estimators[0].where.line, 19);
  EXPECT_EQ(s.estimators[0].where.column, 5);
  EXPECT_EQ(s.estimators[1].name, "dr");

  ASSERT_EQ(s.degradations.size(), 2u);
  EXPECT_EQ(s.degradations[0].name, "smoke_in");
  EXPECT_EQ(s.degradations[0].from_s, 10.0);
  EXPECT_EQ(s.degradations[0].to_s, 30.0);
  EXPECT_EQ(s.degradations[0].params.at("extinction_per_m"), 2.5);
  EXPECT_EQ(s.degradations[0].params.at("radius_m"), 3.0);  // default
  EXPECT_EQ(s.degradations[1].name, "darkness_1");          // "<type>_<index>"
  EXPECT_EQ(s.degradations[1].params.at("light_level"), 0.05);

  ASSERT_EQ(s.expect.size(), 4u);
  EXPECT_EQ(s.expect[0].metric, "ate_rmse_m");
  EXPECT_EQ(s.expect[0].estimator, "so");
  EXPECT_EQ(s.expect[0].max, 0.5);
  EXPECT_FALSE(s.expect[0].min.has_value());
  EXPECT_EQ(s.expect[0].window.kind, eval::Window::Kind::kWhole);
  EXPECT_EQ(s.expect[0].stat, eval::Stat::kMedian);
  EXPECT_EQ(s.expect[0].where.line, 28);
  EXPECT_EQ(s.expect[1].window.kind, eval::Window::Kind::kDuring);
  EXPECT_EQ(s.expect[1].window.name, "smoke_in");
  EXPECT_EQ(s.expect[1].stat, eval::Stat::kP90);
  EXPECT_EQ(s.expect[2].window.kind, eval::Window::Kind::kInZone);
  EXPECT_EQ(s.expect[2].window.name, "corridor");
  EXPECT_EQ(s.expect[2].max_ratio_to, "dr");
  EXPECT_EQ(s.expect[3].estimator, "");
  EXPECT_EQ(s.expect[3].min, 0.8);
  EXPECT_EQ(s.expect[3].stat, eval::Stat::kPassRate);
  EXPECT_EQ(s.expect[3].min_rate, 0.6);
  EXPECT_EQ(s.expect[3].window.kind, eval::Window::Kind::kTimes);
  EXPECT_EQ(s.expect[3].window.from_s, 5.0);
  EXPECT_EQ(s.expect[3].window.to_s, 55.0);
}

// Engine events: the `event` form and the engine metrics.
constexpr const char* kEngines = R"(estimators:
  - {name: so, type: super_odometry}
  - {name: dr, type: imu_dead_reckoning}
degradations:
  - {type: darkness, name: lights_out, from_s: 10, to_s: 18}
expect:
)";

Catalog EngineCatalog() {
  Catalog c = TestCatalog();
  for (const std::string& m : eval::EngineMetricNames()) c.metrics.push_back(m);
  return c;
}

std::string EngineErrorOf(const std::string& expect) {
  try {
    ParseScenario(std::string(kMinimal) + kEngines + expect, "s.yaml", EngineCatalog());
  } catch (const InputError& e) {
    return e.what();
  }
  return "no error";
}

TEST(ScenarioLoaderTest, EngineEventsBecomeDelayBoundsOverTheirDegradation) {
  const Scenario s = ParseScenario(std::string(kMinimal) + kEngines +
                                       "  - {event: engine_off, engine: vision, estimator: so, within_s: 4, after: lights_out}\n"
                                       "  - {event: engine_on, engine: vision, estimator: so, within_s: 3, after: lights_out}\n"
                                       "  - {metric: engine_switches, engine: lidar, estimator: so, max: 2, window: {from_s: 8, to_s: 20}}\n",
                                   "s.yaml", EngineCatalog());
  ASSERT_EQ(s.expect.size(), 3u);
  EXPECT_EQ(s.expect[0].metric, "engine_off_delay_s");
  EXPECT_EQ(s.expect[0].engine, "vision");
  EXPECT_EQ(s.expect[0].estimator, "so");
  EXPECT_EQ(s.expect[0].max, 4.0);
  EXPECT_EQ(s.expect[0].window.kind, eval::Window::Kind::kDuring);
  EXPECT_EQ(s.expect[0].window.name, "lights_out");
  EXPECT_EQ(s.expect[1].metric, "engine_on_delay_s");
  EXPECT_EQ(s.expect[1].max, 3.0);
  EXPECT_EQ(s.expect[2].metric, "engine_switches");
  EXPECT_EQ(s.expect[2].engine, "lidar");
  EXPECT_EQ(s.expect[2].window.kind, eval::Window::Kind::kTimes);
}

TEST(ScenarioLoaderTest, EngineAssertionsNameAnEngineOfAnEstimatorThatSelectsThem) {
  EXPECT_EQ(EngineErrorOf("  - {event: engine_of, engine: vision, estimator: so, within_s: 4, after: lights_out}\n"),
            "s.yaml:13:13: expect[0].event = engine_of: unknown event; valid: engine_off, engine_on");
  EXPECT_EQ(EngineErrorOf("  - {event: engine_off, engine: sonar, estimator: so, within_s: 4, after: lights_out}\n"),
            "s.yaml:13:33: expect[0].engine = sonar: unknown engine; valid: lidar, vision, learned_imu");
  EXPECT_EQ(EngineErrorOf("  - {event: engine_off, engine: vision, estimator: so, within_s: 4, after: fog}\n"),
            "s.yaml:13:76: expect[0].after = fog: unknown event; valid: lights_out");
  EXPECT_EQ(EngineErrorOf("  - {event: engine_off, engine: vision, estimator: dr, within_s: 4, after: lights_out}\n"),
            "s.yaml:13:52: expect[0].estimator = dr: estimator dr is of type imu_dead_reckoning: only "
            "super_odometry selects engines");
  EXPECT_THAT(EngineErrorOf("  - {metric: engine_switches, estimator: so, max: 2}\n"),
              HasSubstr("expect[0].engine"));
  EXPECT_THAT(EngineErrorOf("  - {metric: ate_rmse_m, engine: vision, estimator: so, max: 2}\n"),
              HasSubstr("expect[0].engine = vision: only valid with an engine metric"));
  EXPECT_THAT(EngineErrorOf("  - {event: engine_off, engine: vision, estimator: so, within_s: 4, after: lights_out, max: 3}\n"),
              HasSubstr("max"));
}

TEST(ScenarioLoaderTest, EmptyPresetStartsTheNoiseAtZero) {
  const Scenario s =
      Parse(std::string(kMinimal) + "sensors: {imu: {preset: \"\", gyro_noise_density: 1e-4}}\n");
  EXPECT_EQ(s.sensors.imu.preset, "");
  EXPECT_EQ(s.sensors.imu.noise.gyro_noise_density, 1e-4);
  EXPECT_EQ(s.sensors.imu.noise.gyro_random_walk, 0.0);
  EXPECT_EQ(s.sensors.imu.noise.accel_noise_density, 0.0);
}

// The names the documented example uses, added to the test catalog (the
// real catalog's check is the CLI test that validates the same block).
Catalog DocCatalog() {
  Catalog c = TestCatalog();
  c.worlds["office"].zones.push_back("main_corridor");
  RouteInfo short_loop;  // every platform
  short_loop.closed = true;
  short_loop.waypoints = {Point(0, 0, 0, 1.0), Point(10, 0, 0, 1.0), Point(10, 5, 0, 1.0)};
  c.worlds["office"].routes["short_loop"] = short_loop;
  c.degradation_types.push_back(
      {"imu_noise_scale", "vibration", {{"factor", std::nullopt, 0.0, 100.0, "", "noise multiplier"}}});
  for (const char* m : {"endpoint_drift_pct", "rpe_trans_m_per_m", "robustness_rp"}) c.metrics.push_back(m);
  return c;
}

// The full example of docs/scenario-format.md loads.
TEST(ScenarioLoaderTest, DocumentedExampleLoads) {
  std::ifstream in(std::string(GAUNTLET_SOURCE_ROOT) + "/docs/scenario-format.md");
  ASSERT_TRUE(in) << "docs/scenario-format.md not found";
  std::stringstream doc;
  doc << in.rdbuf();
  const std::string text = doc.str();
  const std::size_t section = text.find("## Full example");
  ASSERT_NE(section, std::string::npos);
  const std::size_t begin = text.find("```yaml\n", section);
  ASSERT_NE(begin, std::string::npos);
  const std::size_t end = text.find("```", begin + 8);
  ASSERT_NE(end, std::string::npos);
  const Scenario s = ParseScenario(text.substr(begin + 8, end - begin - 8), "doc.yaml", DocCatalog());
  EXPECT_EQ(s.name, "vibration-office");
  EXPECT_EQ(s.degradations[1].name, "imu_noise_scale_1");
  EXPECT_EQ(s.expect.size(), 4u);
}

TEST(ScenarioLoaderTest, LoadScenarioReadsAFile) {
  const std::string path = ::testing::TempDir() + "scenario_loader_test.yaml";
  {
    std::ofstream out(path);
    out << kMinimal;
  }
  const Scenario s = LoadScenario(path, TestCatalog());
  EXPECT_EQ(s.file, path);
  EXPECT_EQ(s.name, "minimal");
  std::remove(path.c_str());
}

// ---------------------------------------------------------------------------
// Errors: the whole message, FILE:LINE:COL: FIELD.PATH = VALUE: RULE.

TEST(ScenarioLoaderErrorTest, MissingFileNamesIt) {
  try {
    LoadScenario("/nonexistent/nope.yaml", TestCatalog());
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_STREQ(e.what(), "/nonexistent/nope.yaml: no such scenario file");
  }
}

TEST(ScenarioLoaderErrorTest, UnknownKeyListsTheValidOnes) {
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "sensor: {}\n"),
            "s.yaml:7:1: sensor = {}: unknown key; valid: gauntlet, name, description, seed, "
            "seeds, duration_s, physics_rate_hz, world, platform, route, sensors, estimators, "
            "degradations, expect");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "sensors:\n  imu:\n    rat_hz: 200\n"),
            "s.yaml:9:5: sensors.imu.rat_hz = 200: unknown key; valid: name, preset, rate_hz, "
            "gyro_noise_density, gyro_random_walk, accel_noise_density, accel_random_walk, "
            "gyro_bias_tau_s, accel_bias_tau_s, gyro_turn_on_bias, accel_turn_on_bias, "
            "gyro_scale_error, accel_scale_error, misalignment, gyro_g_sensitivity, "
            "gyro_saturation, accel_saturation, gyro_quantization, accel_quantization, "
            "bandwidth_hz, clock_jitter_s");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) +
                    "estimators:\n  - {name: so, type: super_odometry, params: {gain: 5}}\n"),
            "s.yaml:8:47: estimators[0].params.gain = 5: unknown parameter of estimator type "
            "super_odometry; valid: gamma_threshold, use_vision, mode");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) +
                    "degradations:\n  - {type: darkness, from_s: 1, to_s: 2, level: 0.5}\n"),
            "s.yaml:8:42: degradations[0].level = 0.5: unknown key; valid: type, name, from_s, "
            "to_s, light_level");
}

TEST(ScenarioLoaderErrorTest, WrongTypes) {
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: abc\n"),
            "s.yaml:3:13: duration_s = abc: must be a number");
  // A quoted number is a string.
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: \"30\"\n"),
            "s.yaml:3:13: duration_s = 30: must be a number");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "seeds: 2.5\n"),
            "s.yaml:7:8: seeds = 2.5: must be an integer");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "estimators: {name: dr}\n"),
            "s.yaml:7:13: estimators = {name: dr}: must be a list of {name, type, params}");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) +
                    "estimators:\n  - {name: so, type: super_odometry, params: {use_vision: 1}}\n"),
            "s.yaml:8:59: estimators[0].params.use_vision = 1: must be true or false");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "world: {name: office, offset_m: [1, 2]}\n"),
            "s.yaml:7:1: world = {name: office, offset_m: [1, 2]}: duplicate key; first given "
            "at 4:1");
  EXPECT_EQ(
      ErrorOf("gauntlet: 1\nname: x\nduration_s: 30\nworld: {name: office, offset_m: [1, 2]}\n"),
      "s.yaml:4:33: world.offset_m = [1, 2]: must be a list of 3 numbers [x, y, z]");
  EXPECT_EQ(
      ErrorOf("gauntlet: 1\nname: x\nduration_s: 30\nworld: {name: office, offset_m: [1, a, 2]}\n"),
      "s.yaml:4:37: world.offset_m[1] = a: must be a number");
  EXPECT_EQ(ErrorOf("- 1\n- 2\n"),
            "s.yaml:1:1: scenario = [1, 2]: must be a map of scenario fields");
}

TEST(ScenarioLoaderErrorTest, MissingRequiredFields) {
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: 30\nworld: office\nroute: hall\n"),
            "s.yaml:1:1: platform: is required");
  EXPECT_EQ(ErrorOf("name: x\n"), "s.yaml:1:1: gauntlet: is required");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "expect:\n  - {max: 1}\n"),
            "s.yaml:8:5: expect[0].metric: is required");
  EXPECT_EQ(
      ErrorOf(std::string(kMinimal) + "degradations:\n  - {type: smoke, from_s: 1, to_s: 2}\n"),
      "s.yaml:8:5: degradations[0].extinction_per_m: is required by degradation type smoke");
  EXPECT_EQ(ErrorOf(""), "s.yaml:1:1: scenario: is empty; expected a map of scenario fields");
}

TEST(ScenarioLoaderErrorTest, ValuesOutOfRange) {
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "sensors:\n  imu:\n    rate_hz: -5\n"),
            "s.yaml:9:14: sensors.imu.rate_hz = -5: must be > 0");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "sensors: {imu: {rate_hz: 300}}\n"),
            "s.yaml:7:26: sensors.imu.rate_hz = 300: must divide physics_rate_hz (1000) exactly");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "sensors: {imu: {misalignment: -1e-3}}\n"),
            "s.yaml:7:31: sensors.imu.misalignment = -1e-3: must be >= 0");
  EXPECT_EQ(ErrorOf("gauntlet: 2\n"),
            "s.yaml:1:11: gauntlet = 2: unsupported schema version; must be 1");
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: 90000\n"),
            "s.yaml:3:13: duration_s = 90000: must be in (0, 86400]");
  // Shorter than one physics step, a run would have no state to score.
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: 0.0004\n"),
            "s.yaml:3:13: duration_s = 0.0004: must be at least one physics step (1/physics_rate_hz = 0.001 s)");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "physics_rate_hz: 50\n"),
            "s.yaml:7:18: physics_rate_hz = 50: must be in [100, 10000]");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "physics_rate_hz: 3000\n"),
            "s.yaml:7:18: physics_rate_hz = 3000: must divide 1000000000 (a whole number of ns per "
            "step), e.g. 500, 1000, 2000, 4000");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "seeds: 0\n"),
            "s.yaml:7:8: seeds = 0: must be in [1, 1000]");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "seed: -3\n"), "s.yaml:7:7: seed = -3: must be >= 0");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "seed: 18446744073709551615\nseeds: 3\n"),
            "s.yaml:7:7: seed = 18446744073709551615: with seeds = 3 the last seed, seed + 2, must not exceed "
            "18446744073709551615");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "sensors: {imu: {rate_hz: 0.5}}\n"),
            "s.yaml:7:26: sensors.imu.rate_hz = 0.5: must be at least 1 Hz");
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: Big Name\n"),
            "s.yaml:2:7: name = Big Name: must match [a-z0-9_-]+");
  EXPECT_EQ(
      ErrorOf(std::string(kMinimal) + "estimators:\n  - name: dr\n    type: imu_dead_reckoning\n"
                                      "  - name: so\n    type: super_odometry\n    params:\n"
                                      "      gamma_threshold: 2\n"),
      "s.yaml:13:24: estimators[1].params.gamma_threshold = 2: must be in [0, 1]");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) +
                    "degradations:\n  - {type: darkness, from_s: 10, to_s: 40}\n"),
            "s.yaml:8:40: degradations[0].to_s = 40: must be <= duration_s (30)");
  EXPECT_EQ(
      ErrorOf(std::string(kMinimal) + "degradations:\n  - {type: darkness, from_s: 10, to_s: 5}\n"),
      "s.yaml:8:40: degradations[0].to_s = 5: must be > from_s (10)");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) +
                    "degradations:\n  - {type: smoke, from_s: 1, to_s: 2, extinction_per_m: 25}\n"),
            "s.yaml:8:57: degradations[0].extinction_per_m = 25: must be in [0, 20]");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "expect:\n  - {metric: ate_rmse_m, max: 1, min: 0}\n"),
            "s.yaml:8:39: expect[0].min = 0: give exactly one of max and min");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) +
                    "expect:\n  - {metric: ate_rmse_m, max: 1, window: {from_s: 0, to_s: 31}}\n"),
            "s.yaml:8:60: expect[0].window.to_s = 31: must be <= duration_s (30)");
  EXPECT_EQ(
      ErrorOf(std::string(kMinimal) + "expect:\n  - {metric: ate_rmse_m, max: 1, min_rate: 0.5}\n"),
      "s.yaml:8:44: expect[0].min_rate = 0.5: only valid with stat: pass_rate");
}

TEST(ScenarioLoaderErrorTest, UnknownNamesListTheValidOnes) {
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: 30\nworld: offce\n"),
            "s.yaml:4:8: world = offce: unknown world; valid: calibration_box, office, tunnel");
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: 30\nworld: office\nplatform: boat\n"),
            "s.yaml:5:11: platform = boat: unknown platform; valid: drone, quadruped, wheeled");
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: 30\nworld: office\nplatform: wheeled\n"
                    "route: lap\n"),
            "s.yaml:6:8: route = lap: unknown route of world office; valid: hall, office_loop");
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: 30\nworld: office\nplatform: drone\n"
                    "route: office_loop\n"),
            "s.yaml:6:8: route = office_loop: does not allow platform drone; allowed: wheeled");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "sensors: {imu: {preset: bmi088}}\n"),
            "s.yaml:7:25: sensors.imu.preset = bmi088: unknown IMU preset; valid: adis16448, "
            "d435i, or \"\" for none");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "estimators: [{name: x, type: ekf}]\n"),
            "s.yaml:7:30: estimators[0].type = ekf: unknown estimator type; valid: "
            "imu_dead_reckoning, lio, super_odometry");
  EXPECT_EQ(
      ErrorOf(std::string(kMinimal) + "expect:\n  - {metric: ate_rmse_m, estimator: so, max: 1}\n"),
      "s.yaml:8:37: expect[0].estimator = so: unknown estimator; valid: dr");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "expect:\n  - {metric: ate, max: 1}\n"),
            "s.yaml:8:14: expect[0].metric = ate: unknown metric; valid: ate_rmse_m, drift_pct, "
            "robustness_auc_p, rpe_trans_m");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) +
                    "expect:\n  - {metric: ate_rmse_m, max: 1, window: {in_zone: attic}}\n"),
            "s.yaml:8:52: expect[0].window.in_zone = attic: unknown zone of world office; valid: "
            "corridor, lobby");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) +
                    "degradations:\n  - {type: darkness, from_s: 1, to_s: 2}\n"
                    "expect:\n  - {metric: ate_rmse_m, max: 1, window: {during: smoke}}\n"),
            "s.yaml:10:51: expect[0].window.during = smoke: unknown event; valid: darkness_0");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) + "degradations:\n  - {type: fog, from_s: 1, to_s: 2}\n"),
            "s.yaml:8:12: degradations[0].type = fog: unknown degradation type; valid: darkness, "
            "smoke");
  EXPECT_EQ(
      ErrorOf(std::string(kMinimal) + "expect:\n  - {metric: ate_rmse_m, max: 1, stat: mean}\n"),
      "s.yaml:8:40: expect[0].stat = mean: unknown stat; valid: median, p90, max, pass_rate");
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: 30\nworld: office\nplatform: wheeled\n"
                    "route: {type: spiral}\n"),
            "s.yaml:6:15: route.type = spiral: unknown route type; valid: named, waypoints, loop, "
            "figure8, line, stairs, stop_and_go");
}

TEST(ScenarioLoaderErrorTest, DuplicateKeysAndNames) {
  EXPECT_EQ(
      ErrorOf(std::string(kMinimal) + "sensors:\n  imu:\n    rate_hz: 200\n    rate_hz: 400\n"),
      "s.yaml:10:5: sensors.imu.rate_hz = 400: duplicate key; first given at 9:5");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) +
                    "estimators:\n  - {name: a, type: lio}\n  - {name: a, type: lio}\n"),
            "s.yaml:9:12: estimators[1].name = a: duplicate estimator name; first given at 8:12");
  EXPECT_EQ(ErrorOf(std::string(kMinimal) +
                    "degradations:\n  - {type: darkness, name: darkness_1, from_s: 1, to_s: 2}\n"
                    "  - {type: darkness, from_s: 3, to_s: 4}\n"),
            "s.yaml:9:5: degradations[1] = {type: darkness, from_s: 3, to_s: 4}: its default name "
            "darkness_1 is taken (at 8:28); give it a name");
}

TEST(ScenarioLoaderErrorTest, YamlSyntaxErrorsNameLineAndColumn) {
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: [x, y\nduration_s: 3\n"),
            "s.yaml:3:11: invalid YAML: end of sequence flow not found");
  EXPECT_EQ(ErrorOf("gauntlet: 1\n name: x\n"), "s.yaml:2:6: invalid YAML: illegal map value");
}

TEST(ScenarioLoaderErrorTest, ListedWaypointsMustMatchTheRoute) {
  EXPECT_EQ(
      ErrorOf(
          "gauntlet: 1\nname: x\nduration_s: 30\nworld: office\nplatform: wheeled\n"
          "route: {type: line, length_m: 4, waypoints: [[0, 0, 0, 1, 0], [4, 0.5, 0, 1, 0]]}\n"),
      "s.yaml:6:63: route.waypoints[1] = [4, 0.5, 0, 1, 0]: differs from the route's point "
      "[4, 0, 0, 1, 0]; remove the list to use the route's own");
  EXPECT_EQ(ErrorOf("gauntlet: 1\nname: x\nduration_s: 30\nworld: office\nplatform: wheeled\n"
                    "route: {type: line, waypoints: [[0, 0, 0, 1, 0]]}\n"),
            "s.yaml:6:32: route.waypoints = [[0, 0, 0, 1, 0]]: lists 1 points but the route "
            "gives 2; remove it to use the route's own");
}

// ---------------------------------------------------------------------------
// Overrides.

TEST(ScenarioLoaderOverrideTest, SetsANestedValueCreatingMissingMaps) {
  LoadOptions options;
  options.set_overrides = {"sensors.imu.rate_hz=500", "world.yaw_deg=90"};
  // `world` is a plain name in the file: it cannot take a key.
  EXPECT_EQ(ErrorOf(kMinimal, options),
            "--set world.yaw_deg=90: world = office: is not a map; cannot set world.yaw_deg");
  options.set_overrides = {"sensors.imu.rate_hz=500", "world={name: office, yaw_deg: 90}"};
  const Scenario s = Parse(kMinimal, options);
  EXPECT_EQ(s.sensors.imu.rate_hz, 500.0);
  EXPECT_EQ(s.world.yaw_deg, 90.0);
}

TEST(ScenarioLoaderOverrideTest, SetsAListElement) {
  LoadOptions options;
  options.set_overrides = {"estimators[0].params.gamma_threshold=0.5", "expect[0].max=0.25",
                           "degradations[0].from_s=12"};
  const Scenario s = Parse(kFull, options);
  EXPECT_EQ(std::get<double>(s.estimators[0].params.at("gamma_threshold")), 0.5);
  EXPECT_EQ(std::get<std::string>(s.estimators[0].params.at("mode")), "lidar_only");  // kept
  EXPECT_EQ(s.expect[0].max, 0.25);
  EXPECT_EQ(s.degradations[0].from_s, 12.0);
  // estimators[1] is imu_dead_reckoning, which has no such parameter: the
  // error names the override, not the file.
  options.set_overrides = {"estimators[1].params.gamma_threshold=0.5"};
  EXPECT_EQ(ErrorOf(kFull, options),
            "--set estimators[1].params.gamma_threshold=0.5: estimators[1].params.gamma_threshold "
            "= 0.5: unknown parameter of estimator type imu_dead_reckoning; valid: (none)");
  options.set_overrides = {"route.points[0]=[0, 0, 0, 1]"};
  EXPECT_EQ(ErrorOf(kFull, options),
            "--set route.points[0]=[0, 0, 0, 1]: route.points: does not exist; only map keys can "
            "be created");
  options.set_overrides = {"route.center[5]=1"};
  EXPECT_EQ(ErrorOf(kFull, options),
            "--set route.center[5]=1: route.center[5]: index out of range; the list has 3 items");
  options.set_overrides = {"name[0]=x"};
  EXPECT_EQ(ErrorOf(kFull, options),
            "--set name[0]=x: name = smoke-corridor_2: is not a list; cannot set name[0]");
}

TEST(ScenarioLoaderOverrideTest, ErrorsNameTheOverride) {
  LoadOptions options;
  options.set_overrides = {"sensors.imu.rate_hz=-5"};
  EXPECT_EQ(ErrorOf(kMinimal, options),
            "--set sensors.imu.rate_hz=-5: sensors.imu.rate_hz = -5: must be > 0");
  options.set_overrides = {"sensors.imu.rate=5"};
  EXPECT_THAT(
      ErrorOf(kMinimal, options),
      HasSubstr("--set sensors.imu.rate=5: sensors.imu.rate = 5: unknown key; valid: name,"));
  options.set_overrides = {"estimators[3].type=lio"};
  EXPECT_EQ(
      ErrorOf(kFull, options),
      "--set estimators[3].type=lio: estimators[3]: index out of range; the list has 2 items");
  options.set_overrides = {"sensors..imu=1"};
  EXPECT_EQ(ErrorOf(kMinimal, options),
            "--set sensors..imu=1: sensors..imu: malformed path; expected keys and indices like "
            "a.b[2].c");
  options.set_overrides = {"seeds"};
  EXPECT_EQ(ErrorOf(kMinimal, options),
            "--set seeds: must be PATH=VALUE, e.g. sensors.imu.rate_hz=400");
  options.set_overrides = {"world=[office"};
  EXPECT_EQ(ErrorOf(kMinimal, options),
            "--set world=[office: world = [office: invalid YAML: end of sequence flow not found");
}

TEST(ScenarioLoaderOverrideTest, SeedOptionReplacesTheFilesSeed) {
  LoadOptions options;
  options.seed = 7;
  EXPECT_EQ(Parse(kFull, options).seed, 7u);
  EXPECT_EQ(Parse(kFull).seed, 42u);
  options.seed = 18446744073709551615u;
  EXPECT_EQ(Parse(kMinimal, options).seed, 18446744073709551615u);
}

// ---------------------------------------------------------------------------
// Route geometry.

std::string WithRoute(const std::string& route) {
  return "gauntlet: 1\nname: r\nduration_s: 30\nworld: office\nplatform: wheeled\nroute: " + route +
         "\n";
}

TEST(ScenarioRouteTest, LoopPointsLieOnTheCircle) {
  const RouteSpec r = Parse(WithRoute("{type: loop, center: [1, 2, 0.5], radius_m: 3, laps: 2, "
                                      "speed_mps: 0.7, heading_deg: 0}"))
                          .route;
  const std::size_t per_lap = (r.waypoints.size() - 1) / 2;
  EXPECT_GE(per_lap, 36u);
  EXPECT_EQ(r.waypoints.size(), 2 * per_lap + 1);
  for (const Waypoint& w : r.waypoints) {
    // 1e-12 m: a few ulps of cos/sin scaled by r.
    EXPECT_NEAR((w.p_W - Eigen::Vector3d(1, 2, 0.5)).norm(), 3.0, 1e-12);
    EXPECT_EQ(w.p_W.z(), 0.5);
    EXPECT_EQ(w.speed_mps, 0.7);
  }
  EXPECT_EQ(r.waypoints.front().p_W, r.waypoints.back().p_W);
  // Heading 0, counter-clockwise: starts below the centre, moving +x.
  EXPECT_NEAR(r.waypoints[0].p_W.x(), 1.0, 1e-12);
  EXPECT_NEAR(r.waypoints[0].p_W.y(), -1.0, 1e-12);
  const Eigen::Vector3d step = r.waypoints[1].p_W - r.waypoints[0].p_W;
  EXPECT_GT(step.x(), 0.0);
  EXPECT_GT(step.y(), 0.0);  // turning left
}

TEST(ScenarioRouteTest, Figure8IsTwoTangentLobes) {
  const RouteSpec r =
      Parse(WithRoute("{type: figure8, center: [0, 0, 0], radius_m: 2, laps: 1}")).route;
  const std::size_t per_lap = r.waypoints.size() - 1;
  EXPECT_GE(per_lap, 72u);
  const Eigen::Vector3d c1(0, 2, 0);   // left of heading 0
  const Eigen::Vector3d c2(0, -2, 0);  // right
  int on_left = 0;
  int on_right = 0;
  for (const Waypoint& w : r.waypoints) {
    const double d1 = (w.p_W - c1).norm();
    const double d2 = (w.p_W - c2).norm();
    EXPECT_TRUE(std::abs(d1 - 2.0) < 1e-12 || std::abs(d2 - 2.0) < 1e-12) << w.p_W.transpose();
    on_left += w.p_W.y() > 1e-9;
    on_right += w.p_W.y() < -1e-9;
  }
  EXPECT_EQ(on_left, on_right);
  EXPECT_EQ(on_left + on_right, static_cast<int>(per_lap) - 2);  // all but the centre visits
  EXPECT_EQ(r.waypoints.front().p_W, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.waypoints[per_lap / 2].p_W, Eigen::Vector3d::Zero());
  EXPECT_EQ(r.waypoints.back().p_W, Eigen::Vector3d::Zero());
}

TEST(ScenarioRouteTest, LineHasItsLength) {
  const RouteSpec r =
      Parse(WithRoute("{type: line, start: [1, 1, 0], heading_deg: 45, length_m: 12}")).route;
  ASSERT_EQ(r.waypoints.size(), 2u);
  EXPECT_NEAR((r.waypoints[1].p_W - r.waypoints[0].p_W).norm(), 12.0, 1e-12);
  EXPECT_NEAR(r.waypoints[1].p_W.x(), 1.0 + 12.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(r.waypoints[1].p_W.y(), 1.0 + 12.0 / std::sqrt(2.0), 1e-12);
}

TEST(ScenarioRouteTest, StairsRiseStepsTimesRise) {
  const RouteSpec r = Parse(WithRoute("{type: stairs, start: [0, 0, 1], steps: 12, "
                                      "step_rise_m: 0.18, step_run_m: 0.3, speed_mps: 0.4}"))
                          .route;
  ASSERT_EQ(r.waypoints.size(), 13u);
  EXPECT_NEAR(r.waypoints.back().p_W.z() - r.waypoints.front().p_W.z(), 12 * 0.18, 1e-12);
  EXPECT_NEAR(r.waypoints.back().p_W.x(), 12 * 0.3, 1e-12);
  for (std::size_t i = 1; i < r.waypoints.size(); ++i) {
    EXPECT_GT(r.waypoints[i].p_W.z(), r.waypoints[i - 1].p_W.z());
  }
}

TEST(ScenarioRouteTest, StopAndGoDwellsAtEachStop) {
  const RouteSpec r = Parse(WithRoute("{type: stop_and_go, length_m: 12, stop_every_m: 5, "
                                      "stop_s: 3}"))
                          .route;
  int stops = 0;
  for (const Waypoint& w : r.waypoints) stops += w.dwell_s == 3.0;
  EXPECT_EQ(stops, 2);  // at 5 m and 10 m; the end at 12 m is not a stop
  ASSERT_EQ(r.waypoints.size(), 4u);
  EXPECT_EQ(r.waypoints[1].p_W, Eigen::Vector3d(5, 0, 0));
  EXPECT_EQ(r.waypoints[2].p_W, Eigen::Vector3d(10, 0, 0));
  EXPECT_EQ(r.waypoints[3].p_W, Eigen::Vector3d(12, 0, 0));
  EXPECT_EQ(r.waypoints[3].dwell_s, 0.0);
  // A stop exactly at the end is the end.
  const RouteSpec even =
      Parse(WithRoute("{type: stop_and_go, length_m: 10, stop_every_m: 5}")).route;
  EXPECT_EQ(even.waypoints.size(), 3u);
}

TEST(ScenarioRouteTest, WaypointsRouteKeepsItsPointsAndClosedFlag) {
  const RouteSpec r =
      Parse(WithRoute("{type: waypoints, points: [[0, 0, 0, 1, 5], [3, 0, 0, 2], [3, 3, 0, 1]], "
                      "closed: true}"))
          .route;
  ASSERT_EQ(r.waypoints.size(), 3u);  // the driver closes the path
  EXPECT_TRUE(r.closed);
  EXPECT_EQ(r.waypoints[0].dwell_s, 5.0);
  EXPECT_EQ(r.waypoints[1].speed_mps, 2.0);
  EXPECT_EQ(r.waypoints[2].p_W, Eigen::Vector3d(3, 3, 0));
}

TEST(ScenarioRouteTest, PlacementYawsThenOffsetsNamedRoutes) {
  WorldPlacement world;
  world.yaw_deg = 90.0;
  world.offset_m = Eigen::Vector3d(10, 20, 1);
  const Eigen::Vector3d p = PlacePoint(world, Eigen::Vector3d(1, 0, 0));
  // 1e-15: cos(π/2) is 6e-17 in double.
  EXPECT_NEAR(p.x(), 10.0, 1e-15);
  EXPECT_NEAR(p.y(), 21.0, 1e-15);
  EXPECT_NEAR(p.z(), 1.0, 1e-15);

  const Scenario s = Parse(
      "gauntlet: 1\nname: placed\nduration_s: 30\nplatform: wheeled\nroute: office_loop\n"
      "world: {name: office, offset_m: [10, 20, 1], yaw_deg: 90}\n");
  ASSERT_EQ(s.route.waypoints.size(), 3u);
  const Eigen::Vector3d expected[] = {{10, 21, 1}, {10, 25, 1}, {5, 25, 1.5}};
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR((s.route.waypoints[i].p_W - expected[i]).norm(), 0.0, 1e-14) << i;
  }
  EXPECT_EQ(s.route.waypoints[1].dwell_s, 2.0);
}

// ---------------------------------------------------------------------------
// JSON round trip.

class ScenarioJsonRoundTripTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ScenarioJsonRoundTripTest, ParsingTheJsonGivesTheSameScenario) {
  const Scenario original = Parse(GetParam());
  const nlohmann::json json = ScenarioToJson(original);
  const Scenario again = ParseScenario(json.dump(2), "s.json", TestCatalog());
  ExpectSameScenario(original, again);
  EXPECT_EQ(ScenarioToJson(again), json);
}

INSTANTIATE_TEST_SUITE_P(
    EveryRouteKind, ScenarioJsonRoundTripTest,
    ::testing::Values(
        std::string(kMinimal), std::string(kFull),
        std::string(kMinimal) +
            "sensors: {imu: {preset: \"\", rate_hz: 100, misalignment: 1e-3}}\n",
        WithRoute("{type: figure8, center: [0.1, 0.2, 0.3], radius_m: 1.7, laps: 3, "
                  "heading_deg: -33.3}"),
        WithRoute("{type: line, start: [1, 1, 0], heading_deg: 45, length_m: 12.345}"),
        WithRoute("{type: stairs, start: [0, 0, 1], steps: 7, step_rise_m: 0.19}"),
        WithRoute("{type: stop_and_go, length_m: 12, stop_every_m: 2.2, stop_s: 0.7}"),
        WithRoute("{type: waypoints, points: [[0, 0, 0, 1, 5], [3, 0.1, 0, 2]], closed: true}"),
        "gauntlet: 1\nname: placed\nduration_s: 30\nplatform: wheeled\nroute: office_loop\n"
        "world: {name: office, offset_m: [10, 20, 1], yaw_deg: 33.3}\n"));

TEST(ScenarioJsonTest, WritesTheResolvedValues) {
  const nlohmann::json j = ScenarioToJson(Parse(kFull));
  EXPECT_EQ(j["sensors"]["imu"]["gyro_random_walk"], 2.66e-6);  // from the preset
  EXPECT_EQ(j["estimators"][0]["params"]["use_vision"], true);  // default
  EXPECT_EQ(j["degradations"][1]["name"], "darkness_1");
  EXPECT_EQ(j["route"]["waypoints"].size(), Parse(kFull).route.waypoints.size());
  EXPECT_EQ(j["expect"][3]["min_rate"], 0.6);
}

}  // namespace
}  // namespace gauntlet::harness
