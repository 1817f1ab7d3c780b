// `expect` assertions of a scenario and their evaluation over seeds.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "gauntlet/core/error.h"

namespace gauntlet::eval {

// Which part of a run a metric is computed over.
struct Window {
  enum class Kind { kWhole, kTimes, kDuring, kInZone };
  Kind kind = Kind::kWhole;
  double from_s = 0.0;  // kTimes
  double to_s = 0.0;    // kTimes
  std::string name;     // kDuring: degradation event name; kInZone: zone name
};

// How per-seed values are reduced to one number.
enum class Stat { kMedian, kP90, kMax, kPassRate };

struct Assertion {
  std::string metric;              // a metric name, e.g. "ate_rmse_m"
  std::string estimator;           // instance name; empty = every estimator
  std::optional<double> max;       // value <= max
  std::optional<double> min;       // value >= min (for pass_rate: rate >= min)
  Window window;
  Stat stat = Stat::kMedian;
  std::string max_ratio_to;        // other estimator: bound value/other's value
  std::string engine;              // an engine metric's engine ("lidar", "vision", "learned_imu")
  // kPassRate: the fraction of seeds whose value meets max/min must be >= min_rate.
  double min_rate = 1.0;
  SourceLocation where;            // where it was written
};

}  // namespace gauntlet::eval
