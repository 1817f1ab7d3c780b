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
//   flag_precision           of the (update, axis) pairs flagged weak, the
//                            fraction the reference also calls weak
//   flag_recall              of the (update, axis) pairs the reference calls
//                            weak, the fraction flagged
//   lidar_weight_<axis>,     mean share of the axis's exteroceptive
//   vision_weight_<axis>     information each engine brings (the engine
//                            selection's contribution), over the updates
//                            that report one (NaN: no such column, or none)
// The last two need a reference table (weak_<axis> columns, one row per
// scan, stamped when the estimator received it: harness::
// ReferenceAlignment) and pair each registered update with the reference
// row within 1 ms of it; updates without one are left out. NaN when no
// pair is flagged (precision) or weak in the reference (recall).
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

// The metrics above; `window` empty means the whole run; `reference` may be
// null (flag_precision and flag_recall are then NaN).
std::map<std::string, double> DiagnosticsMetrics(const DiagnosticsTable& table,
                                                 const std::vector<Interval>& window,
                                                 const DiagnosticsTable* reference = nullptr);

// Their names, in report order.
std::vector<std::string> DiagnosticsMetricNames();

// Name → one-sentence definition with units.
std::map<std::string, std::string> DiagnosticsMetricDefinitions();

}  // namespace gauntlet::eval
