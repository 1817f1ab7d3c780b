// Metrics of an estimator's per-update diagnostics (DiagnosticsTable, as
// the LiDAR-inertial odometry writes them), usable in `expect` like any
// trajectory metric, whole-run or windowed:
//   confidence_<axis>        mean γ of the axis over the registered updates
//   weak_fraction_<axis>     fraction of registered updates flagging the axis
//   weak_fraction            fraction flagging any axis
//   flag_latency_<axis>_s    from the window's start to the first update that
//                            flags the axis, s (NaN: never flagged in it)
//   obscurant_fraction       mean fraction of in-range returns removed as
//                            obscurants, over every update
// An update belongs to a window when its time lies in one of the window's
// intervals; a registered update is one whose `registration` column is 0
// (updates without a registration carry no confidences). Every value is NaN
// when the table lacks the columns or no update falls in the window.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "gauntlet/core/diagnostics.h"
#include "gauntlet/eval/metrics.h"

namespace gauntlet::eval {

// The metrics above; `window` empty means the whole run.
std::map<std::string, double> DiagnosticsMetrics(const DiagnosticsTable& table,
                                                 const std::vector<Interval>& window);

// Their names, in report order.
std::vector<std::string> DiagnosticsMetricNames();

// Name → one-sentence definition with units.
std::map<std::string, std::string> DiagnosticsMetricDefinitions();

}  // namespace gauntlet::eval
