// Tests for the LiDAR fields of harness/src/scenario_loader.cpp and the
// degradation types of harness/src/degradations.cpp, against the real
// catalog (BuildCatalog): presets expand, overrides apply and validate with
// file, line, field, value and rule; events carry vectors and choices; the
// resolved JSON loads back to the same scenario.
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "../../harness/src/degradations.h"
#include "gauntlet/core/error.h"
#include "gauntlet/harness/runner.h"
#include "gauntlet/harness/scenario_loader.h"
#include "scenario_snippets.h"

namespace gauntlet::harness {
namespace {

using ::testing::HasSubstr;

using test::ErrorOf;
using test::Parse;
using test::TheCatalog;

TEST(ScenarioLidarTest, PresetThenOverrides) {
  const Scenario s = Parse(R"(sensors:
  lidar: {preset: vlp16, rate_hz: 20, columns: 900, max_range_m: 50, return_mode: dual, reflectivity: {drywall: 0.3}}
)");
  ASSERT_EQ(s.sensors.lidars.size(), 1u);
  const sensors::LidarConfig& l = s.sensors.lidars[0];
  EXPECT_EQ(l.name, "lidar0");
  EXPECT_EQ(l.mount, "lidar0");
  EXPECT_EQ(l.elevations_deg.size(), 16u);
  EXPECT_EQ(l.columns, 900);  // 0.4° at 20 Hz, as the real unit
  EXPECT_EQ(l.rate_hz, 20.0);
  EXPECT_EQ(l.max_range_m, 50.0);
  EXPECT_EQ(l.return_mode, sensors::ReturnMode::kDual);
  EXPECT_EQ(l.reflectivity.at("drywall"), 0.3);
  EXPECT_EQ(l.reflectivity.at("concrete"), 0.35);  // the preset's table stays
}

TEST(ScenarioLidarTest, SeveralLidarsAsAList) {
  const Scenario s = Parse(R"(sensors:
  lidar:
    - {preset: os1_64}
    - {name: top, preset: livox_rosette}
)");
  ASSERT_EQ(s.sensors.lidars.size(), 2u);
  EXPECT_EQ(s.sensors.lidars[0].name, "lidar0");
  EXPECT_EQ(s.sensors.lidars[1].name, "top");
  EXPECT_EQ(s.sensors.lidars[1].pattern, sensors::ScanPattern::kRosette);
}

TEST(ScenarioLidarTest, ErrorsNameFileLineFieldValueAndRule) {
  // A VLP-16 at 20 Hz keeping 1800 columns cannot fire its 16 beams per column.
  EXPECT_THAT(ErrorOf("sensors:\n  lidar: {preset: vlp16, rate_hz: 20}\n"),
              HasSubstr("sensors.lidar.beam_fire_interval_s = 2.304e-06: all beams of a column must fire "
                        "within the column's time"));
  EXPECT_EQ(ErrorOf("sensors:\n  lidar: {preset: hdl64}\n"),
            "s.yaml:8:19: sensors.lidar.preset = hdl64: unknown LiDAR preset; valid: livox_rosette, "
            "os1_128, os1_64, vlp16");
  EXPECT_EQ(ErrorOf("sensors:\n  lidar: {rate_hz: 3}\n"),
            "s.yaml:8:20: sensors.lidar.rate_hz = 3: must divide physics_rate_hz (1000) exactly");
  EXPECT_EQ(ErrorOf("sensors:\n  lidar: {return_mode: first}\n"),
            "s.yaml:8:24: sensors.lidar.return_mode = first: unknown return mode; valid: strongest, last, dual");
  EXPECT_EQ(ErrorOf("sensors:\n  lidar: {min_range_m: 5, max_range_m: 4}\n"),
            "s.yaml:8:10: sensors.lidar.max_range_m = 4: must be > min_range_m (5)");
  EXPECT_EQ(ErrorOf("sensors:\n  lidar: {beams: 3}\n"),
            "s.yaml:8:11: sensors.lidar.beams = 3: unknown key; valid: name, preset, mount, rate_hz, "
            "elevations_deg, columns, return_mode, reflectivity, beam_fire_interval_s, rosette_points_per_s, "
            "rosette_fov_deg, min_range_m, max_range_m, range_noise_m, intensity_scale, detection_threshold, "
            "receiver_noise, medium_range_jitter_m, dropout_probability, default_reflectivity");
  EXPECT_THAT(ErrorOf("sensors:\n  lidar: [{name: a}, {name: a}]\n"), HasSubstr("duplicate sensor name a"));
  EXPECT_EQ(ErrorOf("sensors:\n  lidar: {preset: livox_rosette, columns: 512}\n"),
            "s.yaml:8:43: sensors.lidar.columns = 512: applies to spinning LiDARs only; preset "
            "livox_rosette is a rosette one");
  EXPECT_THAT(ErrorOf("sensors:\n  lidar: {preset: livox_rosette, rosette_points_per_s: 3e10}\n"),
              HasSubstr("sensors.lidar.rosette_points_per_s = 30000000000: at most 4,000,000 points per scan"));
  EXPECT_THAT(ErrorOf("sensors:\n  lidar: {reflectivity: {wood: 2}}\n"),
              HasSubstr("sensors.lidar.reflectivity.wood = 2: must be in [0, 1]"));
  // A kind that is neither the preset's nor any material's of the world or
  // the platform would be ignored.
  EXPECT_THAT(ErrorOf("sensors:\n  lidar: {reflectivity: {drywal: 0.1}}\n"),
              HasSubstr("s.yaml:8:26: sensors.lidar.reflectivity.drywal = 0.1: not a kind of the preset's table, and "
                        "no material of the world or the platform is of it (its name is it or ends in _drywal); "
                        "kinds here: body, concrete, drywall, target, tire"));
  // A material's full name and the platform's own materials are kinds too,
  // and so is any kind of the preset's table (the bundled worlds' kinds).
  const Scenario s = Parse("sensors:\n  lidar: {reflectivity: {calibration_box_target: 0.2, tire: 0.1, bark: 0.4}}\n");
  EXPECT_EQ(s.sensors.lidars[0].reflectivity.at("calibration_box_target"), 0.2);
  EXPECT_EQ(s.sensors.lidars[0].reflectivity.at("tire"), 0.1);
}

TEST(ScenarioLidarTest, SmokeEventCarriesVectorsAndChoices) {
  const Scenario s = Parse(R"(degradations:
  - {type: smoke, name: puff, from_s: 5, to_s: 25, shape: sphere, center_m: [1, 2, 1.5], radius_m: 3,
     visibility_m: 10, ramp_in_s: 2, wind_mps: [0.5, 0, 0], material: dust}
)");
  const DegradationEvent& e = s.degradations.at(0);
  EXPECT_EQ(e.choices.at("shape"), "sphere");
  EXPECT_EQ(e.choices.at("material"), "dust");
  EXPECT_EQ(e.vectors.at("center_m"), Eigen::Vector3d(1, 2, 1.5));
  EXPECT_EQ(e.vectors.at("size_m"), Eigen::Vector3d(10, 10, 4));  // default
  EXPECT_FALSE(e.params.count("alpha_per_m"));
  const sensors::MediumVolume v = MediumVolumeOf(e);
  EXPECT_EQ(v.kind, sensors::MediumKind::kDust);
  EXPECT_EQ(v.shape, sensors::VolumeShape::kSphere);
  EXPECT_NEAR(v.alpha_550_per_m, std::log(20.0) / 10.0, 1e-15);  // ln 20 / MOR
  EXPECT_EQ(v.from, FromSeconds(5.0));
  EXPECT_EQ(v.wind_mps_W, Eigen::Vector3d(0.5, 0, 0));
  // Fog fills all space by default.
  const Scenario f = Parse("degradations:\n  - {type: fog, from_s: 0, to_s: 30, alpha_per_m: 0.02}\n");
  EXPECT_EQ(MediumVolumeOf(f.degradations[0]).shape, sensors::VolumeShape::kEverywhere);
  EXPECT_EQ(MediumVolumeOf(f.degradations[0]).kind, sensors::MediumKind::kFog);
}

TEST(ScenarioLidarTest, DegradationRulesAreChecked) {
  EXPECT_THAT(ErrorOf("degradations:\n  - {type: smoke, from_s: 0, to_s: 5}\n"),
              HasSubstr("degradations[0] = (none): give exactly one of alpha_per_m, visibility_m"));
  EXPECT_THAT(ErrorOf("degradations:\n  - {type: smoke, from_s: 0, to_s: 5, alpha_per_m: 1, visibility_m: 3}\n"),
              HasSubstr("give exactly one of alpha_per_m, visibility_m"));
  EXPECT_EQ(ErrorOf("degradations:\n  - {type: smoke, from_s: 0, to_s: 5, alpha_per_m: 1, shape: cone}\n"),
            "s.yaml:8:62: degradations[0].shape = cone: unknown choice; valid: box, sphere, cylinder, everywhere");
  EXPECT_EQ(ErrorOf("degradations:\n  - {type: smoke, from_s: 0, to_s: 5, alpha_per_m: 1, center_m: [1, 2]}\n"),
            "s.yaml:8:65: degradations[0].center_m = [1, 2]: must be a list of 3 numbers [x, y, z]");
  EXPECT_THAT(ErrorOf("degradations:\n  - {type: smoke, from_s: 0, to_s: 5, alpha_per_m: 1, ramp_in_s: 3, ramp_out_s: 3}\n"),
              HasSubstr("ramp_in_s + ramp_out_s"));
  EXPECT_THAT(ErrorOf("degradations:\n  - {type: lidar_mask, from_s: 0, to_s: 5, el_from_deg: 10, el_to_deg: 0}\n"),
              HasSubstr("el_to_deg = 0 must be > el_from_deg = 10"));
  EXPECT_THAT(ErrorOf("degradations:\n  - {type: lidar_mask, from_s: 0, to_s: 5, az_from_deg: 30, az_to_deg: 30}\n"),
              HasSubstr("az_to_deg = 30 must differ from az_from_deg = 30 (mod 360)"));
  EXPECT_THAT(ErrorOf("degradations:\n  - {type: lidar_dirt, from_s: 0, to_s: 5}\n"),
              HasSubstr("s.yaml:8:5: degradations[0].transmission: is required by degradation type lidar_dirt"));
}

// Occlusion at a time: the events active then, blackouts combined.
TEST(ScenarioLidarTest, OcclusionFollowsTheTimeline) {
  const Scenario s = Parse(R"(degradations:
  - {type: lidar_mask, name: side, from_s: 2, to_s: 4, az_from_deg: 45, az_to_deg: 135, range_m: 0.1}
  - {type: lidar_dirt, from_s: 3, to_s: 6, transmission: 0.7}
  - {type: lidar_blackout, from_s: 5, to_s: 7, probability: 0.5}
  - {type: lidar_blackout, from_s: 5, to_s: 7, probability: 0.5}
)");
  const sensors::LidarOcclusionSchedule schedule = LidarOcclusionScheduleOf(s);
  const auto at = [&](double t_s) { return schedule.At(FromSeconds(t_s)); };
  EXPECT_TRUE(at(1.0).covers.empty());
  const auto at3 = at(3.0);
  ASSERT_EQ(at3.covers.size(), 1u);
  EXPECT_EQ(at3.covers[0].sector.az_from_deg, 45.0);
  EXPECT_EQ(at3.covers[0].range_m, 0.1);
  ASSERT_EQ(at3.dirt.size(), 1u);
  EXPECT_EQ(at3.dirt[0].transmission, 0.7);
  EXPECT_TRUE(at(4.0).covers.empty());  // [from, to)
  EXPECT_DOUBLE_EQ(at(5.5).dropout_probability, 0.75);  // 1 - 0.5 · 0.5
}

// The resolved JSON loads back to the same LiDARs and events.
TEST(ScenarioLidarTest, ResolvedJsonRoundTrips) {
  const Scenario s = Parse(R"(sensors:
  lidar: [{preset: vlp16, columns: 900}, {name: l2, preset: livox_rosette}]
degradations:
  - {type: fog, from_s: 1, to_s: 9, shape: box, visibility_m: 40, wind_mps: [1, 0, 0]}
)");
  const Scenario again = ParseScenario(ScenarioToJson(s).dump(), "again.json", TheCatalog());
  EXPECT_EQ(ScenarioToJson(again).dump(), ScenarioToJson(s).dump());
  ASSERT_EQ(again.sensors.lidars.size(), 2u);
  EXPECT_EQ(again.sensors.lidars[0].columns, 900);
  EXPECT_EQ(again.sensors.lidars[0].elevations_deg, s.sensors.lidars[0].elevations_deg);
  EXPECT_EQ(again.sensors.lidars[1].pattern, sensors::ScanPattern::kRosette);
  EXPECT_EQ(again.degradations[0].vectors, s.degradations[0].vectors);
  EXPECT_EQ(again.degradations[0].choices, s.degradations[0].choices);
  EXPECT_EQ(again.degradations[0].params, s.degradations[0].params);
}

}  // namespace
}  // namespace gauntlet::harness
