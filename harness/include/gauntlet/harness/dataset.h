// The learned inertial odometry's datasets (`gauntlet dataset`). A dataset
// file (schema `gauntlet_dataset: 1`) lists scenario files, each with a
// split; generating it runs every seed of every scenario through the
// harness (IMU and ground truth, plus whatever sensors the scenario's first
// estimator needs for its attitude and biases) and writes one CSV per seed:
//
//   DIR/dataset.json               manifest: name, generator hash, sequences
//   DIR/<scenario>/<seed>.csv      learned_imu::WriteSequenceCsv
//
// The generator hash identifies the data without generating it: FNV-1a 64
// over the dataset file's resolved content (each scenario's fully resolved
// configuration and split) and a probe, the first kProbeSeconds of each
// scenario's first seed as CSV. Any change to the scenarios, the physics,
// the IMU model or the estimator that feeds attitude and biases changes the
// probe, so weights trained on older data are known to be stale.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "gauntlet/core/error.h"
#include "gauntlet/estimator/learned_imu/imu_sequence.h"
#include "gauntlet/harness/catalog.h"
#include "gauntlet/harness/runner.h"

namespace gauntlet::harness {

inline constexpr double kProbeSeconds = 2.0;

struct DatasetEntry {
  std::string scenario_file;  // resolved path
  std::string split;          // "train", "validation" or "test"
  SourceLocation where;
};

struct DatasetSpec {
  std::string file;
  std::string name;
  std::string description;
  std::vector<DatasetEntry> entries;
};

// Reads and validates a dataset file: keys gauntlet_dataset (1), name,
// description (optional), sequences (a list of {scenario, split}); scenario
// paths are relative to the dataset file and each is loaded and validated.
// Throws InputError "FILE:LINE:COL: FIELD = VALUE: RULE".
DatasetSpec LoadDatasetSpec(const std::filesystem::path& path, const Catalog& catalog);

// The generator hash of the header, as 16 hex digits.
std::string DatasetGeneratorHash(const DatasetSpec& spec, const Catalog& catalog);

// Generates the dataset into `out` (replacing a dataset there). The files
// are written into `out`.partial and renamed into place once complete, so a
// failed generation leaves no half-written dataset. Before anything runs,
// `out` must be new, an empty folder or an earlier dataset (a folder with a
// dataset.json), and must hold neither the working folder nor the dataset's
// own files; else InputError naming --out and the rule. The scenarios run
// options.threads at a time; the output does not depend on the thread count.
// Returns the manifest.
nlohmann::json GenerateDataset(const DatasetSpec& spec, const Catalog& catalog, const std::filesystem::path& out,
                               const RunOptions& options);

struct LoadedDataset {
  std::string name;
  std::string generator_hash;
  std::vector<estimator::learned_imu::ImuSequence> train, validation, test;
};

// Reads a generated dataset (its manifest and every sequence). Throws
// InputError naming the file.
LoadedDataset ReadDataset(const std::filesystem::path& dir);

}  // namespace gauntlet::harness
