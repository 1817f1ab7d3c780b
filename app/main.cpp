// gauntlet: the command line. Exit codes: 0 every assertion passed, 1 an
// assertion failed, 2 bad input, 3 a run could not complete.
#include <malloc.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "gauntlet/core/error.h"
#include "gauntlet/core/log.h"
#include "gauntlet/estimator/estimator.h"
#include "gauntlet/harness/dataset.h"
#include "gauntlet/harness/imu_training.h"
#include "gauntlet/harness/runner.h"
#include "gauntlet/harness/scenario_loader.h"
#include "gauntlet/reports/junit.h"
#include "gauntlet/reports/summary_table.h"
#include "gauntlet/sensors/imu_model.h"
#include "gauntlet/sensors/camera_config.h"
#include "gauntlet/sensors/lidar_config.h"
#include "gauntlet/sim/world_info.h"

namespace {

namespace fs = std::filesystem;
using namespace gauntlet;

constexpr int kExitPass = 0;
constexpr int kExitAssertion = 1;
constexpr int kExitInput = 2;
constexpr int kExitRun = 3;

// Scenario files under each path (a file, or every *.yaml below a folder), sorted.
std::vector<std::string> ScenarioFiles(const std::vector<std::string>& paths) {
  std::vector<std::string> files;
  for (const auto& p : paths) {
    if (fs::is_directory(p)) {
      std::vector<std::string> found;
      for (const auto& entry : fs::recursive_directory_iterator(p)) {
        if (entry.is_regular_file() && entry.path().extension() == ".yaml") found.push_back(entry.path().string());
      }
      std::sort(found.begin(), found.end());
      if (found.empty()) throw InputError(p + ": a folder with no scenario files (*.yaml)");
      files.insert(files.end(), found.begin(), found.end());
    } else if (fs::exists(p)) {
      files.push_back(p);
    } else {
      throw InputError(p + ": no such file or directory");
    }
  }
  return files;
}

void PrintAssertions(const reports::RunReport& report) {
  for (const auto& a : report.assertions) {
    std::cout << (a.passed ? "  PASS  " : "  FAIL  ") << a.expression << "  (value " << a.value << ")";
    if (!a.passed) std::cout << "\n        " << a.message;
    std::cout << "\n";
  }
}

std::string Join(const std::vector<std::string>& items) {
  std::string out;
  for (const auto& s : items) out += (out.empty() ? "" : ", ") + s;
  return out;
}

int List() {
  const harness::Catalog catalog = harness::BuildCatalog();
  std::cout << "worlds:\n";
  for (const auto& [name, world] : catalog.worlds) {
    const sim::WorldInfo info = sim::LoadWorldInfo(name);
    std::cout << "  " << name << " — " << info.description << "\n";
    std::cout << "    zones:  " << Join(world.zones) << "\n";
    for (const auto& [route_name, route] : world.routes) {
      std::cout << "    route " << route_name << " (" << Join(route.platforms) << ")\n";
    }
  }
  std::cout << "platforms: " << Join(catalog.platforms) << "\n";
  std::cout << "imu presets: " << Join(sensors::ImuPresetNames()) << "\n";
  std::cout << "lidar presets: " << Join(sensors::LidarPresetNames()) << "\n";
  std::cout << "camera presets: " << Join(sensors::CameraPresetNames()) << "\n";
  std::cout << "estimators:\n";
  for (const auto& t : catalog.estimator_types) std::cout << "  " << t.type << " — " << t.description << "\n";
  std::cout << "degradation types:\n";
  for (const auto& t : catalog.degradation_types) {
    std::cout << "  " << t.type << " — " << t.description << "\n";
    std::vector<std::string> params;
    for (const auto& p : t.params) params.push_back(p.name + (p.unit.empty() ? "" : " [" + p.unit + "]"));
    std::cout << "    " << Join(params) << "\n";
  }
  std::cout << "metrics: " << Join(catalog.metrics) << "\n";
  return kExitPass;
}

// Option checks: an option out of its range is bad input (exit 2) naming
// the option, the value and the rule, before anything runs.
const CLI::Range kThreads(1, 256);
const CLI::Range kCount(1, 1'000'000'000);
// A seed: decimal digits, at most 2^64 − 1 (CLI11 alone would wrap -1 and
// clamp a larger number).
const CLI::Validator kSeed(
    [](std::string& text) {
      std::uint64_t v = 0;
      const auto [end, error] = std::from_chars(text.data(), text.data() + text.size(), v);
      if (text.empty() || error != std::errc() || end != text.data() + text.size()) {
        return "must be a whole number in [0, 18446744073709551615]: " + text;
      }
      return std::string();
    },
    "0..2^64-1");
const CLI::Validator kFinitePositive(
    [](std::string& text) {
      double v = 0.0;
      try {
        std::size_t used = 0;
        v = std::stod(text, &used);
        if (used != text.size()) return std::string("must be a number: ") + text;
      } catch (const std::exception&) {
        return std::string("must be a number: ") + text;
      }
      return std::isfinite(v) && v > 0.0 ? std::string() : "must be a finite number > 0: " + text;
    },
    "> 0");

}  // namespace

int main(int argc, char** argv) {
  // Page faults are expensive on virtual machines: keep freed memory mapped.
  mallopt(M_MMAP_THRESHOLD, 32 * 1024 * 1024);
  mallopt(M_TRIM_THRESHOLD, 256 * 1024 * 1024);

  CLI::App app{"Gauntlet: simulation-in-the-loop degradation tests for robot odometry"};
  app.require_subcommand(1);
  bool verbose = false;
  app.add_flag("-v,--verbose", verbose, "debug logging");

  std::string scenario_path, out_dir = "out";
  std::vector<std::string> sets, paths, estimator_types;
  std::optional<std::uint64_t> seed;
  bool record = false, no_progress = false;
  int threads = 1;

  auto* run = app.add_subcommand("run", "run one scenario");
  run->add_option("scenario", scenario_path, "scenario file")->required();
  run->add_option("--out", out_dir, "output folder")->capture_default_str();
  run->add_option("--set", sets, "override a field: path=value (repeatable)");
  run->add_option("--seed", seed, "override the seed")->check(kSeed);
  run->add_option("--threads", threads, "seeds run in parallel")->capture_default_str()->check(kThreads);
  run->add_flag("--record", record, "also write the sensor streams under sensors/");
  run->add_flag("--no-progress", no_progress, "no progress output");

  auto* validate = app.add_subcommand("validate", "check scenario files without running them");
  validate->add_option("scenarios", paths, "scenario files or folders")->required();

  auto* suite = app.add_subcommand("suite", "run every scenario under the given paths");
  suite->add_option("paths", paths, "scenario files or folders")->required();
  suite->add_option("--out", out_dir, "output folder")->capture_default_str();
  suite->add_option("--threads", threads, "seeds run in parallel")->capture_default_str()->check(kThreads);
  suite->add_flag("--no-progress", no_progress, "no progress output");

  auto* replay = app.add_subcommand("replay", "feed a recorded run's streams to estimators");
  replay->add_option("run_dir", scenario_path, "folder of a run made with --record")->required();
  replay->add_option("--estimator", estimator_types, "estimator type (repeatable); default: the run's");
  replay->add_option("--out", out_dir, "output folder (default: RUN_DIR/replay)");

  std::string dataset_file, dataset_dir, weights_path = "assets/models/learned_imu/shared.pt";
  auto* dataset = app.add_subcommand("dataset", "generate the learned inertial odometry's data from a dataset file");
  dataset->add_option("dataset_file", dataset_file, "dataset file (gauntlet_dataset: 1)")->required();
  dataset->add_option("--out", out_dir, "output folder");
  dataset->add_option("--threads", threads, "scenarios generated in parallel (the output does not depend on it)")
      ->capture_default_str()
      ->check(kThreads);
  dataset->add_flag("--no-progress", no_progress, "no progress output");
  bool hash_only = false;
  dataset->add_flag("--hash-only", hash_only, "print the generator hash (simulating only the probes) and stop");

  std::vector<std::string> platforms;
  estimator::learned_imu::TrainOptions train_options;
  estimator::learned_imu::NetworkConfig network_config;
  int train_threads = 2;
  auto* train = app.add_subcommand("train-imu", "train the learned inertial odometry on a generated dataset");
  train->add_option("dataset_dir", dataset_dir, "a folder written by `gauntlet dataset`")->required();
  train->add_option("--out", weights_path, "weights file; the model card is written next to it (.json)")
      ->capture_default_str();
  train->add_option("--platform", platforms, "train on this platform only (repeatable; default: all, shared model)");
  train->add_option("--steps", train_options.steps, "optimiser steps")->capture_default_str()->check(kCount);
  train->add_option("--mse-steps", train_options.mse_steps, "steps on the MSE loss before the NLL")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  train->add_option("--batch", train_options.batch, "items per step")->capture_default_str()->check(kCount);
  train->add_option("--lr", train_options.learning_rate, "Adam learning rate")->capture_default_str()->check(kFinitePositive);
  train->add_option("--seed", train_options.seed, "item draws and augmentation")->capture_default_str()->check(kSeed);
  train->add_option("--init-seed", network_config.seed, "initial weights")->capture_default_str()->check(kSeed);
  train->add_option("--channels", network_config.channels, "backbone width C")->capture_default_str()->check(kCount);
  train->add_option("--hidden", network_config.hidden, "LSTM hidden size H")->capture_default_str()->check(kCount);
  train->add_option("--validate-every", train_options.validate_every, "steps between validations")
      ->capture_default_str()
      ->check(kCount);
  train->add_flag("--balance-platforms", train_options.balance_platforms,
                  "streams draw each platform equally, then its sequences by length (default: sequences by length)");
  train->add_flag("--nll-trains-mean", train_options.nll_trains_mean,
                  "in the NLL phase the NLL also trains the velocity (default: the variance only)");
  train->add_option("--yaw-range", train_options.yaw_range_deg, "random yaw augmentation, ± degrees (0: off)")
      ->capture_default_str()
      ->check(CLI::Range(0.0, 180.0));
  train->add_option("--threads", train_threads, "torch intra-op threads")->capture_default_str()->check(kThreads);

  std::vector<std::string> eval_models, eval_splits;
  std::string eval_out;
  auto* eval_imu = app.add_subcommand("eval-imu", "compare learned inertial odometry models on a generated dataset");
  eval_imu->add_option("dataset_dir", dataset_dir, "a folder written by `gauntlet dataset`")->required();
  eval_imu->add_option("--model", eval_models, "LABEL=WEIGHTS (repeatable)")->required();
  eval_imu->add_option("--split", eval_splits, "splits evaluated (repeatable; default validation and test)");
  eval_imu->add_option("--out", eval_out, "also write the figures as JSON here");

  harness::AdaptationRequest adapt_request;
  std::string adapt_model, adapt_source, adapt_target;
  auto* adapt_imu = app.add_subcommand("adapt-imu", "LoRA against full fine-tuning on an unseen domain (non-forgetting)");
  adapt_imu->add_option("model", adapt_model, "pretrained weights")->required();
  adapt_imu->add_option("source_dir", adapt_source, "the training dataset (source domain)")->required();
  adapt_imu->add_option("target_dir", adapt_target, "the unseen domain's dataset (train and test splits)")->required();
  adapt_imu->add_option("--head", adapt_request.head, "head given to the unseen platform")->capture_default_str();
  adapt_imu->add_option("--max-adapt-s", adapt_request.max_adapt_s, "s of target data to adapt on")
      ->capture_default_str()
      ->check(kFinitePositive);
  adapt_imu->add_option("--rank", adapt_request.rank, "LoRA rank")->capture_default_str()->check(kCount);
  adapt_imu->add_option("--alpha", adapt_request.alpha, "LoRA scale alpha")->capture_default_str()->check(kFinitePositive);
  adapt_imu->add_option("--steps", adapt_request.steps, "adaptation steps")->capture_default_str()->check(kCount);
  adapt_imu->add_option("--batch", adapt_request.batch, "windows per step")->capture_default_str()->check(kCount);
  adapt_imu->add_option("--lr", adapt_request.learning_rate, "Adam learning rate")->capture_default_str()->check(kFinitePositive);
  adapt_imu->add_option("--seed", adapt_request.seed, "adapter initialisation and window draws")->capture_default_str()->check(kSeed);
  bool adapt_windows = false;
  adapt_imu->add_flag("--single-windows", adapt_windows,
                      "adapt with OnlineAdapter on single windows instead of stateful streams");
  adapt_imu->add_option("--out", eval_out, "also write the figures as JSON here");

  auto* list = app.add_subcommand("list", "show worlds, zones, routes, platforms, presets, estimators, degradations");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is a ParseError too (exit 0); anything else is bad input.
    const int code = app.exit(e);
    return code == 0 ? kExitPass : kExitInput;
  }
  log::SetLevel(verbose ? log::Level::kDebug : log::Level::kInfo);

  try {
    if (list->parsed()) return List();
    const harness::Catalog catalog = harness::BuildCatalog();
    harness::LoadOptions load;
    load.set_overrides = sets;
    load.seed = seed;
    harness::RunOptions options;
    options.record = record;
    options.threads = std::max(1, threads);
    options.progress = !no_progress;

    if (validate->parsed()) {
      int status = kExitPass;
      for (const auto& file : ScenarioFiles(paths)) {
        try {
          harness::CheckRunnable(harness::LoadScenario(file, catalog));
          std::cout << file << ": ok\n";
        } catch (const InputError& e) {
          std::cerr << e.what() << "\n";
          status = kExitInput;
        }
      }
      return status;
    }
    if (run->parsed()) {
      const harness::Scenario scenario = harness::LoadScenario(scenario_path, catalog, load);
      options.out_dir = out_dir;
      const auto report = harness::RunScenario(scenario, catalog, options);
      std::cout << reports::SummaryTable({report});
      PrintAssertions(report);
      std::cout << "reports: " << fs::absolute(out_dir).string() << "/report.html\n";
      return report.passed() ? kExitPass : kExitAssertion;
    }
    if (replay->parsed()) {
      options.out_dir = replay->count("--out") > 0 ? out_dir : (fs::path(scenario_path) / "replay").string();
      const auto report = harness::ReplayRun(scenario_path, catalog, estimator_types, options);
      std::cout << reports::SummaryTable({report});
      PrintAssertions(report);
      std::cout << "reports: " << fs::absolute(options.out_dir).string() << "/report.html\n";
      return report.passed() ? kExitPass : kExitAssertion;
    }
    if (dataset->parsed()) {
      const harness::DatasetSpec spec = harness::LoadDatasetSpec(dataset_file, catalog);
      if (hash_only) {
        std::cout << harness::DatasetGeneratorHash(spec, catalog) << "\n";
        return kExitPass;
      }
      if (dataset->count("--out") == 0) throw InputError("dataset: --out is required unless --hash-only");
      const auto manifest = harness::GenerateDataset(spec, catalog, out_dir, options);
      std::cout << "dataset " << spec.name << ": " << manifest["sequences"].size() << " sequences, generator hash "
                << manifest["generator_hash"].get<std::string>() << "\n"
                << "written: " << fs::absolute(out_dir).string() << "/dataset.json\n";
      return kExitPass;
    }
    if (train->parsed()) {
      harness::ImuTrainingRequest request;
      request.dataset_dir = dataset_dir;
      request.weights_path = weights_path;
      request.platforms = platforms;
      request.network = network_config;
      train_options.threads = std::max(1, train_threads);
      request.options = train_options;
      std::string command = "gauntlet";
      for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];
      request.command = command;
      const auto card = harness::TrainImuModel(request);
      std::cout << "trained in " << card["training"]["wall_s"].get<double>() << " s; validation MSE "
                << card["validation"]["initial_mse"].get<double>() << " -> " << card["validation"]["best_mse"].get<double>()
                << " (m/s)^2 at step " << card["validation"]["best_step"].get<int>() << "\n"
                << "weights: " << weights_path << "\ncard: " << harness::ModelCardPath(weights_path).string() << "\n";
      return kExitPass;
    }
    if (eval_imu->parsed()) {
      harness::ImuEvaluationRequest request;
      request.dataset_dir = dataset_dir;
      for (const auto& m : eval_models) {
        const auto eq = m.find('=');
        if (eq == std::string::npos || eq == 0) throw InputError("--model " + m + ": must be LABEL=WEIGHTS");
        request.models.emplace_back(m.substr(0, eq), m.substr(eq + 1));
      }
      if (!eval_splits.empty()) request.splits = eval_splits;
      std::string table;
      const auto figures = harness::EvaluateImuModels(request, &table);
      std::cout << table;
      if (!eval_out.empty()) {
        std::ofstream out(eval_out);
        out << figures.dump(2) << "\n";
        if (!out) throw RunError(eval_out + ": write failed");
        std::cout << "figures: " << fs::absolute(eval_out).string() << "\n";
      }
      return kExitPass;
    }
    if (adapt_imu->parsed()) {
      adapt_request.model = adapt_model;
      adapt_request.stateful = !adapt_windows;
      adapt_request.source_dir = adapt_source;
      adapt_request.target_dir = adapt_target;
      std::string table;
      const auto figures = harness::AdaptationExperiment(adapt_request, &table);
      std::cout << table;
      if (!eval_out.empty()) {
        std::ofstream out(eval_out);
        out << figures.dump(2) << "\n";
        if (!out) throw RunError(eval_out + ": write failed");
        std::cout << "figures: " << fs::absolute(eval_out).string() << "\n";
      }
      return kExitPass;
    }
    if (suite->parsed()) {
      const auto files = ScenarioFiles(paths);
      std::vector<harness::Scenario> scenarios;
      for (const auto& file : files) scenarios.push_back(harness::LoadScenario(file, catalog));
      // Each scenario writes to <out>/<name>: two of one name would overwrite.
      std::map<std::string, std::string> file_of_name;
      for (const auto& scenario : scenarios) {
        const auto [it, fresh] = file_of_name.emplace(scenario.name, scenario.file);
        if (!fresh) {
          throw InputError(scenario.file + ": name = " + scenario.name + ": already the name of " + it->second +
                           "; the scenarios of a suite need distinct names (each writes to <out>/<name>)");
        }
      }
      std::vector<reports::RunReport> reports_done;
      int status = kExitPass;
      // A scenario that cannot run is reported as failed and the suite goes
      // on: its junit.xml and summary list every scenario.
      for (const auto& scenario : scenarios) {
        options.out_dir = (fs::path(out_dir) / scenario.name).string();
        const auto fail = [&](const std::string& what, int code) {
          std::cerr << "gauntlet: " << what << "\n";
          reports::RunReport failed;
          failed.scenario_name = scenario.name;
          failed.scenario_file = scenario.file;
          failed.seeds = {scenario.seed};
          failed.run_error = what;
          reports_done.push_back(failed);
          status = std::max(status, code);
        };
        try {
          reports_done.push_back(harness::RunScenario(scenario, catalog, options));
          if (!reports_done.back().passed()) status = std::max(status, kExitAssertion);
        } catch (const InputError& e) {
          fail(e.what(), kExitInput);
        } catch (const RunError& e) {
          fail(e.what(), kExitRun);
        } catch (const std::filesystem::filesystem_error& e) {
          fail(std::string("run failed: ") + e.what(), kExitRun);
        }
      }
      fs::create_directories(out_dir);
      reports::WriteJunit(fs::path(out_dir) / "junit.xml", reports_done);
      std::cout << reports::SummaryTable(reports_done);
      for (const auto& r : reports_done) {
        if (!r.passed()) {
          std::cout << r.scenario_name << ":\n";
          PrintAssertions(r);
        }
      }
      std::cout << "reports: " << fs::absolute(out_dir).string() << "/<scenario>/report.html, junit: "
                << fs::absolute(out_dir).string() << "/junit.xml\n";
      return status;
    }
  } catch (const InputError& e) {
    std::cerr << "gauntlet: " << e.what() << "\n";
    return kExitInput;
  } catch (const RunError& e) {
    std::cerr << "gauntlet: run failed: " << e.what() << "\n";
    return kExitRun;
  } catch (const std::exception& e) {
    std::cerr << "gauntlet: run failed: " << e.what() << "\n";
    return kExitRun;
  }
  return kExitPass;
}
