// Tests for eval/engine_metrics.cpp against hand-computed timelines.
#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gauntlet/core/messages.h"
#include "gauntlet/core/time.h"
#include "gauntlet/eval/engine_metrics.h"

namespace gauntlet::eval {
namespace {

EngineEvent Event(double t_s, const char* engine, bool on) { return {FromSeconds(t_s), engine, on, ""}; }

// Vision off at 15 s and on at 24.5 s, off again at 35 s; the LiDAR off
// from 5 s to 6 s. A run of 40 s, a degradation from 12 s to 22 s.
const std::vector<EngineEvent> kEvents = {Event(5.0, "lidar", false), Event(6.0, "lidar", true),
                                          Event(15.0, "vision", false), Event(24.5, "vision", true),
                                          Event(35.0, "vision", false)};

std::map<std::string, double> Vision(const std::vector<Interval>& window) {
  return EngineMetrics(kEvents, "vision", 0, FromSeconds(40.0), window);
}

TEST(EngineMetrics, DelaysFromTheWindowsStartAndEnd) {
  const auto m = Vision({{FromSeconds(12.0), FromSeconds(22.0)}});
  EXPECT_DOUBLE_EQ(m.at("engine_off_delay_s"), 3.0);  // 15 − 12
  EXPECT_DOUBLE_EQ(m.at("engine_on_delay_s"), 2.5);   // 24.5 − 22
  EXPECT_DOUBLE_EQ(m.at("engine_switches"), 1.0);     // the off at 15 s
  EXPECT_DOUBLE_EQ(m.at("engine_on_fraction"), 0.3);  // on 12-15 of 12-22
}

TEST(EngineMetrics, OnAtTheWindowsEndIsNoOnDelayAndNeverBackIsInfinite) {
  const auto m = Vision({{FromSeconds(1.0), FromSeconds(10.0)}});
  EXPECT_DOUBLE_EQ(m.at("engine_off_delay_s"), 14.0);  // the first off after 1 s, at 15 s
  EXPECT_DOUBLE_EQ(m.at("engine_on_delay_s"), 0.0);  // on at 10 s
  EXPECT_DOUBLE_EQ(m.at("engine_switches"), 0.0);
  EXPECT_DOUBLE_EQ(m.at("engine_on_fraction"), 1.0);
  // Off at the window's end and never back: +inf.
  const auto late = Vision({{FromSeconds(30.0), FromSeconds(38.0)}});
  EXPECT_TRUE(std::isinf(late.at("engine_on_delay_s")));
  EXPECT_DOUBLE_EQ(late.at("engine_off_delay_s"), 5.0);
}

TEST(EngineMetrics, TheWholeRunAndOtherEngines) {
  const auto m = Vision({});
  EXPECT_DOUBLE_EQ(m.at("engine_switches"), 3.0);
  // On 0-15 and 24.5-35: 25.5 s of 40.
  EXPECT_DOUBLE_EQ(m.at("engine_on_fraction"), 25.5 / 40.0);
  const auto lidar = EngineMetrics(kEvents, "lidar", 0, FromSeconds(40.0), {});
  EXPECT_DOUBLE_EQ(lidar.at("engine_on_fraction"), 39.0 / 40.0);
  EXPECT_DOUBLE_EQ(lidar.at("engine_switches"), 2.0);
  const auto none = EngineMetrics(kEvents, "sonar", 0, FromSeconds(40.0), {});
  EXPECT_DOUBLE_EQ(none.at("engine_on_fraction"), 1.0);
  EXPECT_TRUE(std::isinf(none.at("engine_off_delay_s")));
}

// The learned inertial engine is the fallback: off until its first switch
// on. On from 8 s to 13 s of a 20 s run.
TEST(EngineMetrics, TheLearnedEngineStartsOff) {
  const std::vector<EngineEvent> events = {Event(8.0, "learned_imu", true), Event(13.0, "learned_imu", false)};
  const auto m = EngineMetrics(events, "learned_imu", 0, FromSeconds(20.0), {});
  EXPECT_DOUBLE_EQ(m.at("engine_on_fraction"), 5.0 / 20.0);
  const auto during = EngineMetrics(events, "learned_imu", 0, FromSeconds(20.0), {{FromSeconds(7.0), FromSeconds(12.0)}});
  EXPECT_DOUBLE_EQ(during.at("engine_on_fraction"), 4.0 / 5.0);
  EXPECT_DOUBLE_EQ(during.at("engine_on_delay_s"), 0.0);  // on at 12 s
  EXPECT_DOUBLE_EQ(during.at("engine_off_delay_s"), 6.0);  // off at 13 s
}

TEST(EngineMetrics, SeveralIntervalsCountTogether) {
  // 10-20 and 30-40: on 10-15 and 30-35 of 20 s; the delays use 10-20.
  const auto m = Vision({{FromSeconds(10.0), FromSeconds(20.0)}, {FromSeconds(30.0), FromSeconds(40.0)}});
  EXPECT_DOUBLE_EQ(m.at("engine_on_fraction"), 0.5);
  EXPECT_DOUBLE_EQ(m.at("engine_switches"), 2.0);
  EXPECT_DOUBLE_EQ(m.at("engine_off_delay_s"), 5.0);
}

TEST(EngineMetrics, AWindowWithNoneOfTheRunsTimeHasNoFigures) {
  // A zone the platform never enters: the runner's window holds one
  // interval before the run ({-2, -1} ns). Vision switches off at 15 s,
  // which must not read as an off delay of 15 s, nor 0 switches or an on
  // fraction of 1 pass a bound.
  for (const auto& window : {std::vector<Interval>{{-2, -1}},
                             std::vector<Interval>{{FromSeconds(50.0), FromSeconds(60.0)}}}) {
    const auto m = Vision(window);
    for (const char* name : {"engine_off_delay_s", "engine_on_delay_s", "engine_switches", "engine_on_fraction"}) {
      EXPECT_TRUE(std::isnan(m.at(name))) << name;
    }
  }
}

}  // namespace
}  // namespace gauntlet::eval
