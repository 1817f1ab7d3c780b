// Metrics of an estimator's engine switches (adaptive engine selection) over
// a window of the run, for `expect` assertions such as "vision switches off
// within 4 s of the lights going out and back on within 4 s of their return".
//
// An engine is on at the start of a run and changes only at its events. For
// a window [from, to] (a degradation's interval, times, or the whole run):
//   engine_off_delay_s  time from `from` to the engine's first switch off at
//                       or after it (+inf when it never switches off);
//   engine_on_delay_s   time from `to` until the engine is on: 0 when it is on
//                       at `to`, else until its first switch on after `to`
//                       (+inf when it never comes back);
//   engine_switches     switches in [from, to];
//   engine_on_fraction  fraction of [from, to] with the engine on.
// A window of several intervals (a zone visited twice) uses the first
// interval for the delays and all of them for the counts and the fraction.
// A window that holds none of the run's time (a zone the platform never
// enters) gives NaN for all four, as every other windowed metric does.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "gauntlet/core/messages.h"
#include "gauntlet/eval/metrics.h"

namespace gauntlet::eval {

std::vector<std::string> EngineMetricNames();
std::map<std::string, std::string> EngineMetricDefinitions();
bool IsEngineMetric(const std::string& metric);

// The metrics of `engine` from `events` (in time order) over `window`
// (empty: the run [run_start, run_end]).
std::map<std::string, double> EngineMetrics(const std::vector<EngineEvent>& events, const std::string& engine,
                                            Timestamp run_start, Timestamp run_end,
                                            const std::vector<Interval>& window);

}  // namespace gauntlet::eval
