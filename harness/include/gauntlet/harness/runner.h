// The run loop: step physics, sample each sensor whose time has come, feed
// the estimators in timestamp order, record estimate and truth, evaluate the
// assertions and write the reports. Also replay of a recorded run.
#pragma once

#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "gauntlet/core/time.h"
#include "gauntlet/estimator/learned_imu/imu_sequence.h"
#include "gauntlet/harness/catalog.h"
#include "gauntlet/harness/scenario.h"
#include "gauntlet/reports/run_report.h"

namespace gauntlet::harness {

struct RunOptions {
  std::string out_dir;    // where outputs go; "" writes nothing
  bool record = false;    // also write the sensor streams (sensors/imu0.csv, ...)
  int threads = 1;        // seeds run in parallel; outputs do not depend on it, >= 1
  bool progress = false;  // progress on stderr (a bar on a terminal, lines otherwise)
  // Called for every message handed to the estimators, in delivery order:
  // the seed, the kind ("imu", "lidar", "camera"), the sensor and the
  // message's stamp (a scan's start, a frame's mid-exposure). Seeds on
  // several threads call it concurrently. For tracing what estimators see.
  std::function<void(std::uint64_t seed, const std::string& kind, const std::string& sensor, Timestamp stamp)>
      on_delivery;
};

// The catalog of names a scenario may use: the bundled worlds (zones,
// routes), platforms, IMU presets, estimator types, degradation types and
// metrics.
Catalog BuildCatalog();

// The degradation types the foundation implements.
std::vector<DegradationTypeSpec> DegradationTypes();

// Metrics computed from the sensor streams rather than from an estimator
// (assertions on them name no estimator).
std::vector<std::string> SensorMetricNames();

// The checks a loaded scenario passes only against what it runs: sensor
// metrics on the whole run and on sensors the scenario has, LiDAR and
// camera events only with that sensor, fixed exposures one at a time and
// within each camera's longest. Throws InputError (file, line, field,
// value, rule). `gauntlet validate` and RunScenario both call it.
void CheckRunnable(const Scenario& scenario);

// Runs every seed of `scenario`, evaluates its assertions and, when
// options.out_dir is set, writes report.json, junit.xml, report.html,
// groundtruth.tum and estimate.<name>.tum (seeds after the first under
// seeds/<seed>/). An earlier run's outputs there are removed first. Throws
// RunError when a seed cannot complete; nothing is written then.
reports::RunReport RunScenario(const Scenario& scenario, const Catalog& catalog,
                               const RunOptions& options);

// Feeds the sensor streams recorded in run_dir (by `run --record`) to
// estimators and evaluates them against the run's ground truth, without
// simulating. `estimator_types` replaces the run's estimators when not empty
// (each instance named after its type). Outputs as RunScenario.
reports::RunReport ReplayRun(const std::string& run_dir, const Catalog& catalog,
                             const std::vector<std::string>& estimator_types,
                             const RunOptions& options);

// The learned inertial odometry's data from `scenario` (`gauntlet
// dataset`): for every seed, each measured IMU sample with the attitude and
// biases the scenario's first estimator reported at that sample (the
// network's view of gravity and bias, never the truth) and the true body
// pose. The scenario's IMU must run at 200 Hz (InputError otherwise); a
// seed that cannot complete throws RunError, as RunScenario.
std::vector<estimator::learned_imu::ImuSequence> RunImuSequences(const Scenario& scenario,
                                                                 const RunOptions& options);

// What a recorded run told its estimators (sensors/context.json written by
// `run --record`). Throws InputError naming the file when it cannot be read
// or lacks a field.
estimator::EstimatorContext ReadEstimatorContext(const std::filesystem::path& path);

}  // namespace gauntlet::harness
