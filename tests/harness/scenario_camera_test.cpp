// Tests for the camera fields of harness/src/scenario_loader.cpp and the
// camera degradation types of harness/src/degradations.cpp, against the real
// catalog: presets expand, overrides (times in ms) apply and validate with
// file, line, field, value and rule; stereo names and sensor names are
// unique; the events turn into the conditions of each frame, ramps
// included; the resolved JSON loads back to the same scenario.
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

TEST(ScenarioCameraTest, PresetThenOverrides) {
  const Scenario s = Parse(R"(sensors:
  camera:
    preset: stereo_752x480
    rate_hz: 10
    color: rgb
    baseline_m: 0.2
    exposure: {mode: fixed, exposure_ms: 4, gain: 2}
    rolling_shutter_ms: 10
    read_noise: 0.004
)");
  ASSERT_EQ(s.sensors.cameras.size(), 1u);
  const sensors::CameraConfig& c = s.sensors.cameras[0];
  EXPECT_EQ(c.name, "cam0");
  EXPECT_EQ(c.right_name, "cam1");
  EXPECT_EQ(c.mount, "cam0");
  EXPECT_TRUE(c.stereo);
  EXPECT_EQ(c.intrinsics.width, 752);
  EXPECT_NEAR(c.intrinsics.fy(), 457.296, 1e-9);
  EXPECT_EQ(c.distortion.k1, -0.28340811);  // the preset's lens stays
  EXPECT_EQ(c.channels, 3);
  EXPECT_EQ(c.baseline_m, 0.2);
  EXPECT_FALSE(c.auto_exposure);
  EXPECT_DOUBLE_EQ(c.fixed_exposure.exposure_s, 0.004);
  EXPECT_EQ(c.fixed_exposure.gain, 2.0);
  EXPECT_DOUBLE_EQ(c.rolling_shutter_s, 0.010);
  EXPECT_EQ(c.sensor.read_noise, 0.004);
}

TEST(ScenarioCameraTest, TheRightImageIsNamedByTheNextNumber) {
  // camN -> cam(N+1) in decimal digits, whatever their count (no integer
  // overflow): cam9 -> cam10, cam099 -> cam100, and past 2^31 and 2^64.
  const std::pair<const char*, const char*> cases[] = {
      {"cam0", "cam1"}, {"cam9", "cam10"}, {"cam099", "cam100"}, {"cam2147483647", "cam2147483648"},
      {"cam99999999999999999999", "cam100000000000000000000"}, {"front", "front_right"}};
  for (const auto& [left, right] : cases) {
    const Scenario s = Parse(std::string("sensors:\n  camera: {preset: stereo_640x480, name: ") + left + "}\n");
    EXPECT_EQ(s.sensors.cameras[0].right_name, right) << left;
  }
}

TEST(ScenarioCameraTest, NamesAreUniqueAcrossSensors) {
  const Scenario s = Parse(R"(sensors:
  camera: [{preset: stereo_640x480}, {preset: mono_640x480, mount: cam0}]
)");
  ASSERT_EQ(s.sensors.cameras.size(), 2u);
  EXPECT_EQ(s.sensors.cameras[1].name, "cam2");  // cam0 and cam1 are the pair
  EXPECT_THAT(ErrorOf("sensors:\n  lidar: {name: cam0}\n  camera: {preset: mono_640x480}\n"),
              HasSubstr("s.yaml:9:11: sensors.camera.name = {preset: mono_640x480}: duplicate sensor name cam0"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: [{preset: stereo_640x480}, {name: cam1}]\n"),
              HasSubstr("duplicate sensor name cam1"));
  // A camera's depth stream (sensors/depth0/ for cam0 with --record) is a
  // name too: another sensor by that name would share its folder.
  EXPECT_THAT(ErrorOf("sensors:\n  camera: [{preset: mono_640x480}, {preset: mono_640x480, name: depth0}]\n"),
              HasSubstr("s.yaml:8:36: sensors.camera[1].name = {preset: mono_640x480, name: depth0}: duplicate sensor name depth0 "
                        "(the depth stream of camera cam0 at 8:12)"));
  EXPECT_THAT(ErrorOf("sensors:\n  lidar: {name: front_depth}\n  camera: {preset: mono_640x480, name: front}\n"),
              HasSubstr("sensors.camera.name = {preset: mono_640x480, name: front}: its depth stream's name is taken: "
                        "front_depth (a LiDAR's)"));
}

// Rules between two of the visual engine's parameters are checked as the
// file is read, at the parameter the file sets, naming both values.
TEST(ScenarioCameraTest, ParameterPairsAreCheckedWhereTheyAreWritten) {
  const std::string head = "sensors:\n  camera: {preset: stereo_640x480}\nestimators:\n  - {name: v, type: vio, params: {";
  EXPECT_THAT(ErrorOf(head + "keyframe_min_tracked: 8}}\n"),
              HasSubstr("s.yaml:10:57: estimators[0].params.keyframe_min_tracked = 8: must be >= min_inliers (12)"));
  EXPECT_THAT(ErrorOf(head + "min_inliers: 50}}\n"),
              HasSubstr("s.yaml:10:48: estimators[0].params.min_inliers = 50: must be <= keyframe_min_tracked "
                        "(40, its default)"));
  EXPECT_THAT(ErrorOf(head + "reject_innovation_chi2: 10}}\n"),
              HasSubstr("estimators[0].params.reject_innovation_chi2 = 10: must be >= max_innovation_chi2 (22.5)"));
  EXPECT_THAT(ErrorOf(head + "max_innovation_chi2: 5000}}\n"),
              HasSubstr("estimators[0].params.max_innovation_chi2 = 5000: must be <= reject_innovation_chi2 "
                        "(2000, its default)"));
  const Scenario s = Parse(head + "min_inliers: 50, keyframe_min_tracked: 50}}\n");
  EXPECT_EQ(std::get<double>(s.estimators[0].params.at("min_inliers")), 50.0);
}

TEST(ScenarioCameraTest, StereoKeysOnAMonoCameraAreErrors) {
  for (const char* key : {"right_name: cam1", "baseline_m: 0.1"}) {
    EXPECT_THAT(ErrorOf(std::string("sensors:\n  camera: {preset: mono_640x480, ") + key + "}\n"),
                HasSubstr("applies to stereo cameras only (stereo: true)"))
        << key;
  }
}

TEST(ScenarioCameraTest, VisualEstimatorsNeedAStereoCamera) {
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {preset: mono_640x480}\nestimators:\n  - {name: v, type: vio}\n"),
              HasSubstr("estimators[0].type = vio: tracks stereo images: the scenario needs a stereo sensors.camera"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {preset: stereo_640x480}\nestimators:\n"
                      "  - {name: v, type: vio, params: {camera: cam1}}\n"),
              HasSubstr("estimators[0].params.camera = cam1: no such stereo camera; valid: cam0"));
  // super_odometry's vision names its camera the same way.
  EXPECT_THAT(ErrorOf("sensors:\n  lidar: {preset: vlp16}\n  camera: {preset: stereo_640x480}\nestimators:\n"
                      "  - {name: so, type: super_odometry, params: {camera: left}}\n"),
              HasSubstr("estimators[0].params.camera = left: no such stereo camera; valid: cam0"));
  // fixed_weight_fusion runs the same engines as super_odometry: both sensors.
  EXPECT_THAT(ErrorOf("sensors:\n  lidar: {preset: vlp16}\nestimators:\n  - {name: f, type: fixed_weight_fusion}\n"),
              HasSubstr("estimators[0].type = fixed_weight_fusion: tracks stereo images"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {preset: stereo_640x480}\nestimators:\n"
                      "  - {name: f, type: fixed_weight_fusion}\n"),
              HasSubstr("registers LiDAR scans"));
  const Scenario s = Parse("sensors:\n  camera: {preset: stereo_640x480}\nestimators:\n  - {name: v, type: vio}\n");
  EXPECT_EQ(s.estimators[0].type, "vio");
}

TEST(ScenarioCameraTest, AParameterOfAnotherShapeIsAnError) {
  // Each would otherwise be read and never used.
  EXPECT_THAT(ErrorOf("degradations:\n  - {type: smoke, name: s, from_s: 1, to_s: 2, shape: box, radius_m: 3, "
                      "alpha_per_m: 1}\n"),
              HasSubstr("degradations[0].radius_m = 3: applies only with shape sphere, cylinder; this event's shape "
                        "is box"));
  EXPECT_THAT(ErrorOf("degradations:\n  - {type: fog, name: f, from_s: 1, to_s: 2, center_m: [1, 2, 3], "
                      "visibility_m: 50}\n"),
              HasSubstr("degradations[0].center_m = [1, 2, 3]: applies only with shape box, sphere, cylinder; this "
                        "event's shape is everywhere"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {preset: mono_640x480}\ndegradations:\n"
                      "  - {type: darkness, name: d, from_s: 1, to_s: 2, size_m: [1, 1, 1]}\n"),
              HasSubstr("degradations[0].size_m = [1, 1, 1]: applies only with region box"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {preset: mono_640x480}\ndegradations:\n"
                      "  - {type: camera_mask, name: m, from_s: 1, to_s: 2, shape: rect, radius: 0.3}\n"),
              HasSubstr("degradations[0].radius = 0.3: applies only with shape circle; this event's shape is rect"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {preset: mono_640x480}\ndegradations:\n"
                      "  - {type: glare, name: g, from_s: 1, to_s: 2, source: sun, position_m: [0, 0, 0]}\n"),
              HasSubstr("must not be zero"));
  // The same parameters with their own shape load.
  const Scenario s = Parse("sensors:\n  camera: {preset: mono_640x480}\ndegradations:\n"
                           "  - {type: smoke, name: s, from_s: 1, to_s: 2, shape: cylinder, radius_m: 3, height_m: 2, "
                           "alpha_per_m: 1}\n"
                           "  - {type: camera_mask, name: m, from_s: 1, to_s: 2, shape: circle, radius: 0.3}\n");
  EXPECT_EQ(s.degradations[0].params.at("radius_m"), 3.0);
}

TEST(ScenarioCameraTest, CountsAreWholeNumbers) {
  // A count is never rounded: 2.5 solver iterations or blobs is a mistake.
  EXPECT_THAT(ErrorOf("sensors:\n  lidar: {preset: vlp16}\n  camera: {preset: stereo_640x480}\nestimators:\n"
                      "  - {name: so, type: super_odometry, params: {max_outer_iterations: 2.5}}\n"),
              HasSubstr("estimators[0].params.max_outer_iterations = 2.5: must be a whole number"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {preset: stereo_640x480}\nestimators:\n"
                      "  - {name: v, type: vio, params: {max_features: 100.5}}\n"),
              HasSubstr("estimators[0].params.max_features = 100.5: must be a whole number"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {preset: mono_640x480}\ndegradations:\n"
                      "  - {type: camera_dirt, name: mud, from_s: 6, to_s: 9, count: 2.5}\n"),
              HasSubstr("degradations[0].count = 2.5: must be a whole number"));
  const Scenario s = Parse("sensors:\n  camera: {preset: stereo_640x480}\nestimators:\n"
                           "  - {name: v, type: vio, params: {max_features: 100}}\n");
  EXPECT_EQ(std::get<double>(s.estimators[0].params.at("max_features")), 100.0);
}

TEST(ScenarioCameraTest, ErrorsNameFileLineFieldValueAndRule) {
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {preset: fisheye}\n"),
              HasSubstr("s.yaml:8:20: sensors.camera.preset = fisheye: unknown camera preset; valid: mono_640x480, "
                        "stereo_640x480, stereo_752x480"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {rate_hz: 30}\n"),
              HasSubstr("sensors.camera.rate_hz = 30: must divide physics_rate_hz (1000) exactly"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {color: sepia}\n"),
              HasSubstr("sensors.camera.color = sepia: must be grey or rgb"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {distortion: [0.1, 0.2]}\n"),
              HasSubstr("sensors.camera.distortion = [0.1, 0.2]: must list 4 or 5 coefficients"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {baseline_m: 0.1}\n"),
              HasSubstr("sensors.camera.baseline_m = 0.1: applies to stereo cameras only"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {exposure: {max_exposure_ms: 80}}\n"),
              HasSubstr("s.yaml:8:40: sensors.camera.exposure.max_exposure_ms = 80: must fit in the frame period (50 ms)"));
  // A rule between fields is reported at the field it names, with the other
  // value.
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {preset: mono_640x480,\n    rolling_shutter_bands: 600}\n"),
              HasSubstr("s.yaml:9:28: sensors.camera.rolling_shutter_bands = 600: must be in [2, height = 480]"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {exposure: {mode: manual}}\n"),
              HasSubstr("sensors.camera.exposure.mode = manual: must be auto or fixed"));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {shutter: rolling}\n"), HasSubstr("sensors.camera.shutter"));
  // k1 = -0.9: the distorted radius peaks at 0.41, inside the image corner's 0.96.
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {distortion: [-0.9, 0, 0, 0]}\n"),
              HasSubstr("sensors.camera.distortion = [-0.9, 0, 0, 0, 0]: "));
  EXPECT_THAT(ErrorOf("sensors:\n  camera: {distortion: [-0.9, 0, 0, 0]}\n"), HasSubstr("fold"));
}

TEST(ScenarioCameraTest, EventRulesAreChecked) {
  const std::string camera = "sensors:\n  camera: {preset: mono_640x480}\ndegradations:\n";
  EXPECT_THAT(ErrorOf(camera + "  - {type: camera_mask, from_s: 1, to_s: 2, u0: 0.6, u1: 0.4}\n"),
              HasSubstr("a rect needs u1 > u0 and v1 > v0"));
  EXPECT_THAT(ErrorOf(camera + "  - {type: lighting, from_s: 1, to_s: 2, level: 0.5, ramp_in_s: 1, ramp_out_s: 1}\n"),
              HasSubstr("ramp_in_s + ramp_out_s must not exceed the event's duration"));
  EXPECT_THAT(ErrorOf(camera + "  - {type: glare, from_s: 1, to_s: 2, source: moon}\n"),
              HasSubstr("source = moon"));
  EXPECT_THAT(ErrorOf(camera + "  - {type: exposure, from_s: 1, to_s: 2}\n"), HasSubstr("exposure_ms"));
}

// The events at a frame's time: lighting ramps multiply, darkness in a box
// becomes a dark region, masks, dirt, blackout, drops, freezes and a fixed
// exposure apply while active.
TEST(ScenarioCameraTest, ConditionsFollowTheTimeline) {
  const Scenario s = Parse(R"(sensors:
  camera: {preset: mono_640x480}
degradations:
  - {type: lighting, name: dusk, from_s: 2, to_s: 10, level: 0.2, ramp_in_s: 4}
  - {type: darkness, name: cellar, from_s: 5, to_s: 8, region: box, center_m: [1, 2, 1], size_m: [2, 2, 2], level: 0.1}
  - {type: camera_mask, name: tape, from_s: 6, to_s: 7, shape: circle, radius: 0.1}
  - {type: camera_dirt, name: mud, from_s: 6, to_s: 9, count: 12}
  - {type: camera_blackout, name: hand, from_s: 20, to_s: 21}
  - {type: frame_drop, name: usb, from_s: 22, to_s: 23, probability: 0.5}
  - {type: frame_drop, name: stall, from_s: 22, to_s: 23, mode: freeze}
  - {type: exposure, name: manual, from_s: 24, to_s: 25, exposure_ms: 8, gain: 4}
  - {type: glare, name: lamp, from_s: 26, to_s: 27, position_m: [3, 0, 2]}
)");
  EXPECT_EQ(CameraConditionsAt(s, 1.0).light_level, 1.0);
  EXPECT_DOUBLE_EQ(CameraConditionsAt(s, 4.0).light_level, 1.0 + 0.5 * (0.2 - 1.0));  // half-way up the ramp
  const sensors::CameraConditions at6 = CameraConditionsAt(s, 6.5);
  EXPECT_DOUBLE_EQ(at6.light_level, 0.2);
  ASSERT_EQ(at6.dark_regions.size(), 1u);
  EXPECT_EQ(at6.dark_regions[0].min_W, Eigen::Vector3d(0, 1, 0));
  EXPECT_EQ(at6.dark_regions[0].max_W, Eigen::Vector3d(2, 3, 2));
  EXPECT_DOUBLE_EQ(at6.dark_regions[0].level, 0.1);
  ASSERT_EQ(at6.masks.size(), 1u);
  EXPECT_EQ(at6.masks[0].shape, sensors::LensMask::Shape::kCircle);
  EXPECT_EQ(at6.dirt.count, 12);
  EXPECT_TRUE(CameraConditionsAt(s, 7.5).masks.empty());
  EXPECT_EQ(CameraConditionsAt(s, 10.0).light_level, 1.0);  // [from, to)
  EXPECT_TRUE(CameraConditionsAt(s, 20.5).blackout);
  EXPECT_EQ(CameraConditionsAt(s, 22.5).drop_probability, 0.5);
  EXPECT_EQ(CameraConditionsAt(s, 22.5).freeze_probability, 1.0);
  ASSERT_TRUE(CameraConditionsAt(s, 24.5).exposure.has_value());
  EXPECT_DOUBLE_EQ(CameraConditionsAt(s, 24.5).exposure->exposure_s, 0.008);
  EXPECT_FALSE(CameraConditionsAt(s, 25.5).exposure.has_value());
  ASSERT_EQ(CameraConditionsAt(s, 26.5).glare.size(), 1u);
  EXPECT_FALSE(CameraConditionsAt(s, 26.5).glare[0].at_infinity);
}

TEST(ScenarioCameraTest, ResolvedJsonRoundTrips) {
  const Scenario s = Parse(R"(sensors:
  camera: [{preset: stereo_752x480, rate_hz: 10, exposure: {max_gain: 8}}, {name: rear, preset: mono_640x480, color: rgb, distortion: [-0.1, 0.01, 0, 0, 0.001]}]
degradations:
  - {type: darkness, from_s: 1, to_s: 9, region: box, size_m: [3, 3, 3]}
)");
  const Scenario again = ParseScenario(ScenarioToJson(s).dump(), "again.json", TheCatalog());
  EXPECT_EQ(ScenarioToJson(again).dump(), ScenarioToJson(s).dump());
  ASSERT_EQ(again.sensors.cameras.size(), 2u);
  EXPECT_EQ(again.sensors.cameras[0].auto_exposure_limits.max_gain, 8.0);
  EXPECT_EQ(again.sensors.cameras[1].distortion.k3, 0.001);
  EXPECT_EQ(again.sensors.cameras[1].channels, 3);
  EXPECT_EQ(again.degradations[0].choices, s.degradations[0].choices);
}

}  // namespace
}  // namespace gauntlet::harness
