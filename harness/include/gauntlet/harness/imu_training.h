// `gauntlet train-imu`: trains the learned inertial odometry on a generated
// dataset and writes the weights with their model card, the record of what
// the weights are: the dataset and its generator hash, the network, the
// seeds and options, the command, the training time and the validation
// figures. A card whose generator hash differs from the dataset file's
// current one (DatasetGeneratorHash) marks the weights stale.
#pragma once

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "gauntlet/estimator/learned_imu/inertial_network.h"
#include "gauntlet/estimator/learned_imu/training.h"
#include "gauntlet/harness/dataset.h"

namespace gauntlet::harness {

struct ImuTrainingRequest {
  std::filesystem::path dataset_dir;   // a generated dataset (GenerateDataset)
  std::filesystem::path weights_path;  // where the weights go; the card is <weights>.json
  // Platforms trained on (one head each); empty: every platform of the
  // dataset's training split (the shared model).
  std::vector<std::string> platforms;
  estimator::learned_imu::NetworkConfig network;  // heads are filled from the platforms
  estimator::learned_imu::TrainOptions options;
  std::string command;  // the command line, for the card
};

// Trains, writes the weights and the card, and returns the card. Throws
// InputError for a platform the dataset does not hold.
nlohmann::json TrainImuModel(const ImuTrainingRequest& request);

struct ImuEvaluationRequest {
  std::filesystem::path dataset_dir;
  // (label, weights) of each model compared; a model is evaluated on the
  // sequences of the platforms it has heads for.
  std::vector<std::pair<std::string, std::filesystem::path>> models;
  std::vector<std::string> splits = {"validation", "test"};
};

// `gauntlet eval-imu`: every model, and the constant-velocity baseline (each
// platform's mean training velocity), streamed over every sequence of the
// chosen splits (learned_imu::EvaluateSequence). Returns the figures as JSON
// ({"sequences": [{sequence, platform, split, distance_m, duration_s,
// "models": {label: {ate_m, drift_pct, velocity_rmse_mps}}}], "platforms":
// {platform: {distance_m, "models": {label: {ate_m, drift_pct, sequences}}}}},
// the platform figures being means over its sequences) and the table in
// `table`: one row per sequence, then one per platform, ATE and drift per
// model, as the paper's learned-IMU table.
nlohmann::json EvaluateImuModels(const ImuEvaluationRequest& request, std::string* table);

// `gauntlet adapt-imu`: the paper's domain-adaptation and non-forgetting
// experiment. A pretrained model meets an unseen platform through one of its
// heads; it streams the target dataset's `train` split (at most
// max_adapt_s of it, the data a robot gathers while its LiDAR is healthy,
// labelled here by the truth) and adapts on those windows, once with LoRA
// adapters (W0 frozen) and once by full fine-tuning, with the same
// optimiser, learning rate and steps. Reported: the ATE and drift on the
// target's `test` split and on the source dataset's validation and test
// sequences of the head's platform, before and after each adaptation.
struct AdaptationRequest {
  std::filesystem::path model;           // pretrained weights
  std::filesystem::path source_dir;      // the training dataset (source domain)
  std::filesystem::path target_dir;      // the unseen domain: train (adaptation) and test splits
  std::string head = "ugv";              // the head the unseen platform is given
  double max_adapt_s = 60.0;             // s of target data adaptation may use
  int rank = 4;
  double alpha = 8.0;
  int steps = 200;
  int batch = 32;
  double learning_rate = 1e-3;
  std::uint64_t seed = 1;
  // true: adapt as Train does, streams of M windows with the LSTM state
  // carried (truncated BPTT), the weights kept at the best MSE on the
  // adaptation data itself; false: OnlineAdapter steps over single windows
  // with the states they were streamed with.
  bool stateful = true;
};

// Returns {"source": [...], "target": [...], "rows": {pretrained, lora,
// full: {target_ate_m, target_drift_pct, source_ate_m, source_change_pct,
// source_ate_detached_m, source_change_detached_pct, trainable, wall_s}}}
// and the table in `table`. The source figures are given with the adapters
// on (one model serving both domains) and detached (W0 alone, one adapter
// per domain; for full fine-tuning the same as on).
nlohmann::json AdaptationExperiment(const AdaptationRequest& request, std::string* table);

// The card's path for a weights file: the same path with ".json".
std::filesystem::path ModelCardPath(const std::filesystem::path& weights_path);

}  // namespace gauntlet::harness
