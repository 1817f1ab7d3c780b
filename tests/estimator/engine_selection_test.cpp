// Tests for estimator/fusion: the engines' contributions and their switches
// against hand-computed sequences.
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "gauntlet/core/error.h"
#include "gauntlet/core/time.h"
#include "gauntlet/estimator/engine_selection.h"

namespace gauntlet::estimator {
namespace {

TEST(Contribution, IsTheEngineShareOfTheExteroceptiveInformation) {
  Vector6d engine, prior;
  engine << 3.0, 1.0, 0.0, 0.0, 9.0, -1.0;
  prior << 1.0, 1.0, 2.0, 0.0, 1.0, 1.0;
  const Vector6d c = Contribution(engine, prior);
  EXPECT_DOUBLE_EQ(c(0), 0.75);  // 3 / (3 + 1)
  EXPECT_DOUBLE_EQ(c(1), 0.5);
  EXPECT_DOUBLE_EQ(c(2), 0.0);   // nothing from the engine
  EXPECT_DOUBLE_EQ(c(3), 0.0);   // no information on the axis at all
  EXPECT_DOUBLE_EQ(c(4), 0.9);
  EXPECT_DOUBLE_EQ(c(5), 0.0);   // a negative (round-off) share counts as none
}

// Updates at 10 Hz from t = 0 with the contribution `c(k)` of update k;
// returns the events.
template <typename F>
std::vector<EngineEvent> Feed(EngineSwitch& sw, int updates, F c) {
  std::vector<EngineEvent> events;
  for (int k = 0; k < updates; ++k) {
    if (auto e = sw.Update(FromSeconds(0.1 * k), c(k))) events.push_back(*e);
  }
  return events;
}

TEST(EngineSwitch, GoesOffAfterAWholeWindowBelowTheThreshold) {
  EngineSwitch sw("vision", EngineSelectionParams{});
  // 0.05 < 0.10 from t = 0: the run reaches 3 s at the update at t = 3.0 s.
  const std::vector<EngineEvent> events = Feed(sw, 40, [](int) { return 0.05; });
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].t, FromSeconds(0.1 * 30));
  EXPECT_EQ(events[0].engine, "vision");
  EXPECT_FALSE(events[0].on);
  EXPECT_EQ(events[0].reason, "contribution at most 0.050 < 0.1 for 3.0 s");
  EXPECT_FALSE(sw.on());
}

TEST(EngineSwitch, OneGoodUpdateRestartsTheWindow) {
  EngineSwitch sw("lidar", EngineSelectionParams{});
  // Low except at update 15 (t = 1.5 s): the run starts again at 1.6 s and
  // completes at 4.6 s.
  const std::vector<EngineEvent> events = Feed(sw, 60, [](int k) { return k == 15 ? 0.2 : 0.01; });
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].t, FromSeconds(0.1 * 46));
}

TEST(EngineSwitch, ComesBackOnceItsWouldBeContributionRecovers) {
  EngineSelectionParams p;
  p.on_window_s = 2.0;
  EngineSwitch sw("vision", p);
  // Off at 3.0 s; from update 50 (5.0 s) it would contribute 0.3 again: on
  // at 7.0 s. At most two switches for the transition.
  const std::vector<EngineEvent> events = Feed(sw, 100, [](int k) { return k < 50 ? 0.0 : 0.3; });
  ASSERT_EQ(events.size(), 2u);
  EXPECT_FALSE(events[0].on);
  EXPECT_EQ(events[0].t, FromSeconds(3.0));
  EXPECT_TRUE(events[1].on);
  EXPECT_EQ(events[1].t, FromSeconds(0.1 * 70));
  EXPECT_EQ(events[1].reason, "contribution at least 0.300 >= 0.1 for 2.0 s");
  EXPECT_TRUE(sw.on());
}

TEST(EngineSwitch, AContributionAtTheThresholdKeepsTheEngineOn) {
  EngineSwitch sw("lidar", EngineSelectionParams{});
  EXPECT_TRUE(Feed(sw, 100, [](int) { return 0.10; }).empty());
}

TEST(EngineSelectionParams, InvalidValuesNameTheField) {
  EngineSelectionParams p;
  p.min_contribution = 1.5;
  try {
    p.Validate("estimators.so.params");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("estimators.so.params.engine_min_contribution = 1.5: must be in (0, 1)"),
              std::string::npos)
        << e.what();
  }
  p = EngineSelectionParams{};
  p.off_window_s = 0.0;
  EXPECT_THROW(p.Validate(), InputError);
}

}  // namespace
}  // namespace gauntlet::estimator
