// The result of running one scenario (over one or more seeds), as the writers
// in reports/ turn it into report.json, junit.xml, report.html and TUM files.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gauntlet/core/diagnostics.h"
#include "gauntlet/core/messages.h"

namespace gauntlet::reports {

// One evaluated `expect` assertion.
struct AssertionResult {
  std::string expression;  // as written, e.g. "ate_rmse_m[dr] <= 0.5 (median)"
  std::string metric;      // metric name, e.g. "ate_rmse_m"
  std::string estimator;   // estimator instance name the assertion bounds
  std::string comparison;  // "max" (value <= bound) or "min" (value >= bound)
  double value = 0.0;      // NaN when the metric could not be computed
  double bound = 0.0;      // the bound the value is compared with
  bool passed = false;     // whether the value meets the bound
  std::string message;     // why it failed, empty when passed
};

// A time span shown on plots: a degradation event or a zone visit.
struct TimelineSpan {
  std::string label;    // event name or zone name
  std::string kind;     // degradation type, or "zone"
  double from_s = 0.0;  // s from the scenario start, span start
  double to_s = 0.0;    // s from the scenario start, span end (>= from_s)
};

// A camera frame shown in the HTML report's strip: the first frame at or
// after a moment of interest (the run's start, a degradation's start or end).
struct FrameThumbnail {
  double t_s = 0.0;              // the frame's stamp, s from the scenario start
  std::string label;             // what the moment is, e.g. "lights_out starts"
  std::string camera;            // the camera's name
  std::vector<std::uint8_t> png;  // the downscaled frame, PNG bytes
};

// One seed of one estimator.
struct EstimatorSeedResult {
  std::uint64_t seed = 0;                 // the seed of this run
  std::map<std::string, double> metrics;  // name -> value (NaN = not computable)
  Trajectory estimate;                    // IMU-rate estimate stream
  // Per-update diagnostics and stage timing (empty for an estimator
  // without exteroceptive updates).
  DiagnosticsTable diagnostics;
  DiagnosticsTable timing;
  // Every engine switch of an estimator with adaptive engine selection
  // (engine_selection true).
  bool engine_selection = false;
  std::vector<EngineEvent> engine_events;
};

// One estimator of a scenario over every seed it was run with.
struct EstimatorResult {
  std::string name;                        // instance name from the scenario
  std::string type;                        // factory type
  std::vector<EstimatorSeedResult> seeds;  // in seed order; seeds[0] is the primary run
};

// How long a run took, in wall-clock and simulated seconds.
struct RunTiming {
  double wall_s = 0.0;  // wall-clock time of all seeds
  double sim_s = 0.0;   // simulated time of all seeds
  // Simulated seconds per wall-clock second (0 when wall_s is 0).
  double realtime_factor() const { return wall_s > 0.0 ? sim_s / wall_s : 0.0; }
};

// Everything one scenario run (over all its seeds) produced.
struct RunReport {
  std::string scenario_name;                 // the scenario's name
  std::string scenario_file;                 // path of the scenario file
  std::string description;                   // the scenario's description text
  std::vector<std::uint64_t> seeds;          // seeds[0] is the primary seed
  nlohmann::json config;                     // the fully resolved scenario
  RunTiming timing;                          // wall-clock and simulated time of all seeds
  std::vector<GroundTruthTrajectory> truth;  // one per seed, IMU rate
  std::vector<EstimatorResult> estimators;   // in scenario order, names unique
  std::vector<AssertionResult> assertions;   // every evaluated `expect` assertion
  std::vector<TimelineSpan> timeline;        // degradations and zone visits of seed 0
  std::vector<FrameThumbnail> frames;        // camera frames of seed 0 at the timeline's moments
  std::map<std::string, std::string> metric_definitions;  // name -> definition text
  // Metrics of the sensor streams (not of an estimator), one map per seed in
  // seed order; empty when no assertion asked for them.
  std::vector<std::map<std::string, double>> sensor_metrics;
  // How the metrics were computed (association tolerance, RPE spacings), name -> value.
  std::map<std::string, double> evaluation;
  // Why the run could not complete (a RunError); empty when it completed.
  // A report with an error carries no results; JUnit shows it as an error.
  std::string run_error;
  // True when the run completed and every assertion passed (also when there
  // are none).
  bool passed() const;
};

}  // namespace gauntlet::reports
