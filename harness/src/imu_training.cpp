#include "gauntlet/harness/imu_training.h"

#include <algorithm>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <map>
#include <set>

#include "gauntlet/core/log.h"

namespace gauntlet::harness {

namespace fs = std::filesystem;
namespace li = estimator::learned_imu;
using json = nlohmann::json;

namespace {

std::vector<li::ImuSequence> OfPlatforms(const std::vector<li::ImuSequence>& all, const std::set<std::string>& keep) {
  std::vector<li::ImuSequence> out;
  for (const auto& s : all) {
    if (keep.count(s.platform) != 0) out.push_back(s);
  }
  return out;
}

}  // namespace

fs::path ModelCardPath(const fs::path& weights_path) {
  fs::path p = weights_path;
  p.replace_extension(".json");
  return p;
}

json TrainImuModel(const ImuTrainingRequest& request) {
  const LoadedDataset data = ReadDataset(request.dataset_dir);
  std::set<std::string> available;
  for (const auto& s : data.train) available.insert(s.platform);
  std::set<std::string> platforms(request.platforms.begin(), request.platforms.end());
  if (platforms.empty()) platforms = available;
  for (const auto& p : platforms) {
    if (available.count(p) == 0) {
      std::string valid;
      for (const auto& a : available) valid += (valid.empty() ? "" : ", ") + a;
      throw InputError("train-imu: platform '" + p + "' has no training sequences in " +
                       request.dataset_dir.string() + " (platforms: " + valid + ")");
    }
  }
  const auto train = OfPlatforms(data.train, platforms);
  const auto validation = OfPlatforms(data.validation, platforms);
  if (validation.empty()) throw InputError("train-imu: no validation sequences for the chosen platforms");

  li::NetworkConfig config = request.network;
  config.heads.assign(platforms.begin(), platforms.end());
  li::InertialNetwork network(config);
  li::TrainOptions options = request.options;
  const auto user_callback = options.on_validation;
  options.on_validation = [&](int step, double train_loss, double val_mse) {
    log::Info("train-imu: step " + std::to_string(step) + "/" + std::to_string(options.steps) + "  train loss " +
              std::to_string(train_loss) + "  validation MSE " + std::to_string(val_mse) + " (m/s)^2");
    if (user_callback) user_callback(step, train_loss, val_mse);
  };
  const li::TrainResult result = li::Train(network, train, validation, options);

  // Validation MSE per platform, streamed as on line is not what the
  // selection used; these are the selection's figures (runs of M windows).
  json per_platform = json::object();
  for (const auto& p : platforms) {
    per_platform[p] = li::ValidationMse(network, OfPlatforms(validation, {p}), options.sequence_windows, options.threads);
  }
  fs::create_directories(request.weights_path.parent_path().empty() ? fs::path(".") : request.weights_path.parent_path());
  network.Save(request.weights_path);

  json card;
  card["schema"] = "gauntlet.model_card/1";
  card["weights"] = request.weights_path.filename().string();
  card["dataset"] = {{"name", data.name},
                     {"generator_hash", data.generator_hash},
                     {"train_sequences", train.size()},
                     {"validation_sequences", validation.size()}};
  std::ifstream manifest(request.dataset_dir / "dataset.json");
  if (manifest) card["dataset"]["dataset_file"] = json::parse(manifest).value("dataset_file", "");
  double train_s = 0.0;
  for (const auto& s : train) train_s += static_cast<double>(s.samples.size()) / li::kSampleRateHz;
  card["dataset"]["train_hours"] = train_s / 3600.0;
  card["network"] = {{"channels", config.channels},
                     {"hidden", config.hidden},
                     {"heads", config.heads},
                     {"seed", config.seed},
                     {"parameters", network.ParameterCount()}};
  card["training"] = {{"steps", options.steps},
                      {"batch", options.batch},
                      {"sequence_windows", options.sequence_windows},
                      {"learning_rate", options.learning_rate},
                      {"mse_steps", options.mse_steps},
                      {"yaw_range_deg", options.yaw_range_deg},
                      {"gyro_noise", options.gyro_noise},
                      {"accel_noise", options.accel_noise},
                      {"gyro_bias", options.gyro_bias},
                      {"accel_bias", options.accel_bias},
                      {"seed", options.seed},
                      {"threads", options.threads},
                      {"wall_s", result.wall_s}};
  card["validation"] = {{"initial_mse", result.initial_val_mse},
                        {"best_mse", result.best_val_mse},
                        {"best_step", result.best_step},
                        {"per_platform_mse", per_platform},
                        {"curve", {{"step", result.steps}, {"train_loss", result.train_loss}, {"mse", result.val_mse}}}};
  card["command"] = request.command;
  std::ofstream out(ModelCardPath(request.weights_path));
  out << card.dump(2) << "\n";
  if (!out) throw RunError(ModelCardPath(request.weights_path).string() + ": write failed");
  return card;
}

json EvaluateImuModels(const ImuEvaluationRequest& request, std::string* table) {
  const LoadedDataset data = ReadDataset(request.dataset_dir);
  std::vector<std::pair<std::string, li::InertialNetwork>> models;
  for (const auto& [label, path] : request.models) models.emplace_back(label, li::InertialNetwork::Load(path));
  li::SetComputeThreads(1);
  std::map<std::string, std::vector<li::ImuSequence>> train_of;
  for (const auto& s : data.train) train_of[s.platform].push_back(s);
  std::vector<std::pair<std::string, const li::ImuSequence*>> sequences;
  for (const std::string& split : request.splits) {
    const auto& list = split == "train" ? data.train : split == "validation" ? data.validation : data.test;
    if (split != "train" && split != "validation" && split != "test") {
      throw InputError("eval-imu: split '" + split + "' must be train, validation or test");
    }
    for (const auto& s : list) sequences.emplace_back(split, &s);
  }
  const std::string kBaseline = "constant_velocity";
  json out;
  out["dataset"] = {{"name", data.name}, {"generator_hash", data.generator_hash}};
  out["sequences"] = json::array();
  std::vector<std::string> labels;
  for (const auto& m : models) labels.push_back(m.first);
  labels.push_back(kBaseline);
  std::ostringstream t;
  t << std::left << std::setw(40) << "sequence" << std::setw(11) << "platform" << std::right << std::setw(9)
    << "dist m";
  for (const auto& l : labels) t << std::setw(22) << (l + " ATE m/drift%");
  t << "\n";
  for (const auto& [split, seq] : sequences) {
    json row = {{"sequence", seq->name}, {"platform", seq->platform}, {"split", split}};
    json figures = json::object();
    li::SequenceFigures any;
    for (auto& [label, net] : models) {
      const auto& heads = net.config().heads;
      if (std::find(heads.begin(), heads.end(), seq->platform) == heads.end()) continue;
      const li::SequenceFigures f = li::EvaluateSequence(net, *seq);
      figures[label] = {{"ate_m", f.ate_m}, {"drift_pct", f.drift_pct}, {"velocity_rmse_mps", f.velocity_rmse_mps}};
      any = f;
    }
    const auto train = train_of.find(seq->platform);
    if (train != train_of.end()) {
      const li::SequenceFigures f = li::EvaluateConstantVelocity(*seq, li::MeanWindowVelocity(train->second));
      figures[kBaseline] = {{"ate_m", f.ate_m}, {"drift_pct", f.drift_pct}, {"velocity_rmse_mps", f.velocity_rmse_mps}};
      any = f;
    }
    row["distance_m"] = any.distance_m;
    row["duration_s"] = any.duration_s;
    row["models"] = figures;
    t << std::left << std::setw(40) << (seq->name + " (" + split + ")") << std::setw(11) << seq->platform << std::right
      << std::setw(9) << std::fixed << std::setprecision(1) << any.distance_m;
    for (const auto& l : labels) {
      std::ostringstream cell;
      if (figures.contains(l)) {
        cell << std::fixed << std::setprecision(2) << figures[l]["ate_m"].get<double>() << " / " << std::setprecision(1)
             << figures[l]["drift_pct"].get<double>();
      } else {
        cell << "-";
      }
      t << std::setw(22) << cell.str();
    }
    t << "\n";
    out["sequences"].push_back(row);
  }
  if (table != nullptr) *table = t.str();
  return out;
}

}  // namespace gauntlet::harness
