#include "gauntlet/eval/engine_metrics.h"

#include <algorithm>
#include <limits>

namespace gauntlet::eval {

std::vector<std::string> EngineMetricNames() {
  return {"engine_off_delay_s", "engine_on_delay_s", "engine_switches", "engine_on_fraction"};
}

std::map<std::string, std::string> EngineMetricDefinitions() {
  return {{"engine_off_delay_s", "time from the window's start to the engine's first switch off at or after it, s (+inf: never)"},
          {"engine_on_delay_s", "time from the window's end until the engine is on, s (0: on at the end; +inf: never back)"},
          {"engine_switches", "switches of the engine, on or off, inside the window"},
          {"engine_on_fraction", "fraction of the window's time with the engine on"}};
}

bool IsEngineMetric(const std::string& metric) {
  const auto names = EngineMetricNames();
  return std::find(names.begin(), names.end(), metric) != names.end();
}

std::map<std::string, double> EngineMetrics(const std::vector<EngineEvent>& all, const std::string& engine,
                                            Timestamp run_start, Timestamp run_end,
                                            const std::vector<Interval>& window) {
  std::vector<EngineEvent> events;
  for (const EngineEvent& e : all) {
    if (e.engine == engine) events.push_back(e);
  }
  const std::vector<Interval> intervals = window.empty() ? std::vector<Interval>{{run_start, run_end}} : window;
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  // A window that holds none of the run's time (a zone never entered) has
  // no engine figures.
  const bool selects_time = std::any_of(intervals.begin(), intervals.end(), [&](const Interval& i) {
    return i.to > i.from && i.to >= run_start && i.from <= run_end;
  });
  if (!selects_time) {
    return {{"engine_off_delay_s", nan}, {"engine_on_delay_s", nan}, {"engine_switches", nan}, {"engine_on_fraction", nan}};
  }
  // On at a time: the state after the last event at or before it. The
  // exteroceptive engines start on; the learned inertial engine, the
  // fallback, starts off.
  const bool starts_on = engine != "learned_imu";
  const auto on_at = [&](Timestamp t) {
    bool on = starts_on;
    for (const EngineEvent& e : events) {
      if (e.t > t) break;
      on = e.on;
    }
    return on;
  };
  const Interval& first = intervals.front();
  double off_delay = inf, on_delay = inf;
  for (const EngineEvent& e : events) {
    if (!e.on && e.t >= first.from) {
      off_delay = ToSeconds(e.t - first.from);
      break;
    }
  }
  if (on_at(first.to)) {
    on_delay = 0.0;
  } else {
    for (const EngineEvent& e : events) {
      if (e.on && e.t > first.to) {
        on_delay = ToSeconds(e.t - first.to);
        break;
      }
    }
  }
  double switches = 0.0, on_ns = 0.0, total_ns = 0.0;
  for (const Interval& i : intervals) {
    if (i.to < i.from) continue;
    total_ns += static_cast<double>(i.to - i.from);
    Timestamp t = i.from;
    bool on = on_at(i.from);
    for (const EngineEvent& e : events) {
      if (e.t < i.from || e.t > i.to) continue;
      switches += 1.0;
      if (on) on_ns += static_cast<double>(e.t - t);
      t = e.t;
      on = e.on;
    }
    if (on) on_ns += static_cast<double>(i.to - t);
  }
  return {{"engine_off_delay_s", off_delay},
          {"engine_on_delay_s", on_delay},
          {"engine_switches", switches},
          {"engine_on_fraction", total_ns > 0.0 ? on_ns / total_ns : nan}};
}

}  // namespace gauntlet::eval
