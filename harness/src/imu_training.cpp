#include "gauntlet/harness/imu_training.h"

#include <array>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <map>
#include <set>
#include <sstream>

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
  // The outputs are checked before training, which takes minutes: the
  // weights and the card beside them must be two files that can be written.
  const fs::path& weights = request.weights_path;
  const std::string flag = "train-imu --out " + weights.string();
  if (weights.empty() || weights.filename().empty()) throw InputError(flag + ": must name a weights file");
  if (ModelCardPath(weights) == weights) {
    throw InputError(flag + ": is the model card's own name (" + ModelCardPath(weights).string() +
                     "); give the weights another extension, e.g. .pt");
  }
  std::error_code ec;
  for (const fs::path& f : {weights, ModelCardPath(weights)}) {
    if (fs::is_directory(f, ec)) throw InputError(flag + ": " + f.string() + " is a folder");
  }
  const fs::path folder = weights.parent_path().empty() ? fs::path(".") : weights.parent_path();
  fs::create_directories(folder, ec);
  if (!fs::is_directory(folder, ec)) {
    throw InputError(flag + ": the folder " + folder.string() + " cannot be made (" + ec.message() + ")");
  }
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

  // Validation MSE per platform (streamed whole, as the selection's).
  json per_platform = json::object();
  for (const auto& p : platforms) {
    per_platform[p] = li::ValidationMse(network, OfPlatforms(validation, {p}), options.threads);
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
                      {"nll_lr_scale", options.nll_lr_scale},
                      {"nll_trains_mean", options.nll_trains_mean},
                      {"balance_platforms", options.balance_platforms},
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
  // Labels name the table's columns and the figures' keys: each once, and
  // not the baseline's; a split once (else its sequences count twice).
  const std::string kBaseline = "constant_velocity";
  std::set<std::string> labels_seen, splits_seen;
  for (const auto& [label, path] : request.models) {
    if (label == kBaseline || !labels_seen.insert(label).second) {
      throw InputError("eval-imu --model " + label + "=" + path.string() + ": label " + label +
                       (label == kBaseline ? " is the constant-speed baseline's" : " given twice") +
                       "; each model needs its own label");
    }
  }
  for (const std::string& split : request.splits) {
    if (!splits_seen.insert(split).second) throw InputError("eval-imu --split " + split + ": given twice");
  }
  const LoadedDataset data = ReadDataset(request.dataset_dir);
  std::vector<std::pair<std::string, li::InertialNetwork>> models;
  json stale = json::object();
  for (const auto& [label, path] : request.models) {
    models.emplace_back(label, li::InertialNetwork::Load(path));
    // A model evaluated on the dataset its card says it was trained on, but
    // of another generator hash: the data or the weights moved since.
    const fs::path card_path = ModelCardPath(path);
    if (!fs::exists(card_path)) continue;
    json card;
    try {
      std::ifstream in(card_path);
      card = json::parse(in);
    } catch (const json::exception& e) {
      throw InputError(card_path.string() + ": the model card of " + path.string() + " is not valid JSON: " + e.what());
    }
    const json& trained = card.value("dataset", json::object());
    if (trained.value("name", "") == data.name && trained.value("generator_hash", "") != data.generator_hash) {
      const std::string hash = trained.value("generator_hash", "");
      log::Warn("eval-imu: model " + label + " (" + path.string() + ") was trained on dataset " + data.name +
                " of generator hash " + hash + "; " + request.dataset_dir.string() + " has hash " +
                data.generator_hash + ": its figures here are not those of its card (stale weights or data)");
      stale[label] = hash;
    }
  }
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
  json out;
  out["dataset"] = {{"name", data.name}, {"generator_hash", data.generator_hash}};
  // Models whose card names this dataset with another generator hash: label -> the card's hash.
  out["stale_models"] = stale;
  out["sequences"] = json::array();
  std::vector<std::string> labels;
  for (const auto& m : models) labels.push_back(m.first);
  labels.push_back(kBaseline);
  std::size_t name_w = std::string("sequence").size();
  for (const auto& [split, seq] : sequences) name_w = std::max(name_w, seq->name.size() + split.size() + 3);
  name_w += 2;
  std::vector<std::size_t> cell_w;
  for (const auto& l : labels) cell_w.push_back(std::max<std::size_t>(l.size() + 2, 16));
  std::ostringstream t;
  const auto header = [&](const std::string& first) {
    t << std::left << std::setw(static_cast<int>(name_w)) << first << std::setw(11) << "platform" << std::right
      << std::setw(9) << "dist m";
    for (std::size_t i = 0; i < labels.size(); ++i) t << std::setw(static_cast<int>(cell_w[i])) << labels[i];
    t << "\n";
  };
  const auto cells = [&](const json& figures) {
    for (std::size_t i = 0; i < labels.size(); ++i) {
      std::ostringstream cell;
      if (figures.contains(labels[i])) {
        cell << std::fixed << std::setprecision(2) << figures[labels[i]]["ate_m"].get<double>() << " / "
             << std::setprecision(1) << figures[labels[i]]["drift_pct"].get<double>();
      } else {
        cell << "-";
      }
      t << std::setw(static_cast<int>(cell_w[i])) << cell.str();
    }
    t << "\n";
  };
  t << "ATE m / end-point drift % of the distance, each sequence streamed whole from a zero state\n";
  header("sequence");
  // Per platform: the sums for the mean over its sequences.
  std::map<std::string, std::map<std::string, std::array<double, 3>>> sums;  // ate, drift, count
  std::map<std::string, double> platform_distance;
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
    for (const auto& [label, f] : figures.items()) {
      auto& sum = sums[seq->platform][label];
      sum[0] += f["ate_m"].get<double>();
      sum[1] += f["drift_pct"].get<double>();
      sum[2] += 1.0;
    }
    platform_distance[seq->platform] += any.distance_m;
    row["distance_m"] = any.distance_m;
    row["duration_s"] = any.duration_s;
    row["models"] = figures;
    t << std::left << std::setw(static_cast<int>(name_w)) << (seq->name + " (" + split + ")") << std::setw(11)
      << seq->platform << std::right << std::setw(9) << std::fixed << std::setprecision(1) << any.distance_m;
    cells(figures);
    out["sequences"].push_back(row);
  }
  // The paper's table: one column per method, one row per platform, the
  // mean over that platform's sequences.
  t << "\nmean over each platform's sequences\n";
  header("platform");
  out["platforms"] = json::object();
  for (const auto& [platform, by_label] : sums) {
    json figures = json::object();
    for (const auto& [label, sum] : by_label) {
      figures[label] = {{"ate_m", sum[0] / sum[2]}, {"drift_pct", sum[1] / sum[2]}, {"sequences", sum[2]}};
    }
    out["platforms"][platform] = {{"distance_m", platform_distance[platform]}, {"models", figures}};
    t << std::left << std::setw(static_cast<int>(name_w)) << platform << std::setw(11) << "" << std::right
      << std::setw(9) << std::fixed << std::setprecision(1) << platform_distance[platform];
    cells(figures);
  }
  if (table != nullptr) *table = t.str();
  return out;
}

namespace {

// The mean ATE and drift of `network` through `head` over sequences.
std::pair<double, double> MeanFigures(li::InertialNetwork& network, const std::vector<const li::ImuSequence*>& seqs,
                                      int head) {
  double ate = 0.0, drift = 0.0;
  for (const auto* s : seqs) {
    const li::SequenceFigures f = li::EvaluateSequence(network, *s, head);
    ate += f.ate_m;
    drift += f.drift_pct;
  }
  const auto n = static_cast<double>(std::max<std::size_t>(1, seqs.size()));
  return {ate / n, drift / n};
}

// The first `seconds` of a sequence.
li::ImuSequence Head(const li::ImuSequence& s, double seconds) {
  li::ImuSequence out = s;
  const std::size_t n = std::min(s.samples.size(), static_cast<std::size_t>(std::llround(seconds * li::kSampleRateHz)) + 1);
  out.samples.resize(n);
  return out;
}

}  // namespace

json AdaptationExperiment(const AdaptationRequest& request, std::string* table) {
  const LoadedDataset source = ReadDataset(request.source_dir);
  const LoadedDataset target = ReadDataset(request.target_dir);
  li::SetComputeThreads(1);
  std::vector<const li::ImuSequence*> source_seqs, target_seqs;
  for (const auto* list : {&source.validation, &source.test}) {
    for (const auto& s : *list) {
      if (s.platform == request.head) source_seqs.push_back(&s);
    }
  }
  for (const auto& s : target.test) target_seqs.push_back(&s);
  if (source_seqs.empty()) throw InputError("adapt-imu: the source dataset has no validation or test sequence of " + request.head);
  if (target.train.empty() || target_seqs.empty()) {
    throw InputError("adapt-imu: the target dataset needs a train split (adaptation data) and a test split");
  }
  std::vector<li::ImuSequence> adapt;
  double adapt_s = 0.0;
  for (const auto& s : target.train) {
    const double left = request.max_adapt_s - adapt_s;
    if (left < 1.0 + 1.0 / li::kSampleRateHz) break;
    adapt.push_back(Head(s, left));
    adapt_s += static_cast<double>(adapt.back().samples.size() - 1) / li::kSampleRateHz;
  }

  json out;
  out["request"] = {{"head", request.head},      {"max_adapt_s", request.max_adapt_s}, {"adapt_s", adapt_s},
                    {"rank", request.rank},      {"alpha", request.alpha},             {"steps", request.steps},
                    {"batch", request.batch},    {"learning_rate", request.learning_rate},
                    {"seed", request.seed}};
  for (const auto* s : source_seqs) out["source"].push_back(s->name);
  for (const auto* s : target_seqs) out["target"].push_back(s->name);

  li::InertialNetwork base = li::InertialNetwork::Load(request.model);
  const int head = base.HeadIndex(request.head);
  const auto [target0, target_drift0] = MeanFigures(base, target_seqs, head);
  const auto [source0, source_drift0] = MeanFigures(base, source_seqs, head);
  out["rows"]["pretrained"] = {{"target_ate_m", target0},  {"target_drift_pct", target_drift0},
                               {"source_ate_m", source0},  {"source_change_pct", 0.0},
                               {"source_ate_detached_m", source0}, {"source_change_detached_pct", 0.0},
                               {"trainable", 0},           {"wall_s", 0.0}};
  for (const bool lora : {true, false}) {
    li::InertialNetwork net = base.Clone();
    if (lora) net.AddLora(request.rank, request.alpha, request.seed);
    const auto set = lora ? li::TrainableSet::kLora : li::TrainableSet::kAll;
    const auto wall_start = std::chrono::steady_clock::now();
    if (request.stateful) {
      // Streams over the adaptation data with the LSTM state carried
      // (Train), the data relabelled for the head the platform is given.
      std::vector<li::ImuSequence> data = adapt;
      for (auto& s : data) s.platform = request.head;
      li::TrainOptions o;
      o.steps = request.steps;
      o.batch = request.batch;
      o.learning_rate = request.learning_rate;
      o.mse_steps = request.steps;
      o.trainable = set;
      o.seed = request.seed;
      o.validate_every = std::max(1, request.steps / 10);
      li::Train(net, data, data, o);
    } else {
      li::OnlineAdapter adapter(net, set, request.learning_rate, 1 << 20, request.seed);
      for (const auto& s : adapt) li::StreamSequence(net, s, head, &adapter);
      for (int k = 0; k < request.steps; ++k) adapter.Step(request.batch);
    }
    const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
    const auto [t_ate, t_drift] = MeanFigures(net, target_seqs, head);
    const auto [s_ate, s_drift] = MeanFigures(net, source_seqs, head);
    // The source domain with the adapters detached (W0 alone, as a robot
    // that keeps one adapter per domain runs there); full fine-tuning has
    // nothing to detach.
    double s_detached = s_ate;
    if (lora) {
      li::InertialNetwork detached = net.Clone();
      detached.RemoveLora();
      s_detached = MeanFigures(detached, source_seqs, head).first;
    }
    out["rows"][lora ? "lora" : "full"] = {{"target_ate_m", t_ate},
                                           {"target_drift_pct", t_drift},
                                           {"source_ate_m", s_ate},
                                           {"source_change_pct", 100.0 * (s_ate - source0) / source0},
                                           {"source_ate_detached_m", s_detached},
                                           {"source_change_detached_pct", 100.0 * (s_detached - source0) / source0},
                                           {"trainable", net.TrainableCount(set)},
                                           {"wall_s", wall_s}};
  }
  if (table != nullptr) {
    std::ostringstream t;
    t << std::left << std::setw(22) << "model" << std::right << std::setw(14) << "target ATE m" << std::setw(14)
      << "target drift%" << std::setw(14) << "source ATE m" << std::setw(16) << "source change%" << std::setw(20)
      << "detached change%" << std::setw(12) << "trainable" << "\n";
    for (const char* row : {"pretrained", "lora", "full"}) {
      const json& r = out["rows"][row];
      const std::string label = std::string(row) == "lora"   ? "LoRA r=" + std::to_string(request.rank)
                                : std::string(row) == "full" ? "full fine-tuning"
                                                             : "pretrained";
      t << std::left << std::setw(22) << label << std::right << std::fixed << std::setprecision(3) << std::setw(14)
        << r["target_ate_m"].get<double>() << std::setprecision(2) << std::setw(14) << r["target_drift_pct"].get<double>()
        << std::setprecision(3) << std::setw(14) << r["source_ate_m"].get<double>() << std::setprecision(1)
        << std::setw(16) << r["source_change_pct"].get<double>() << std::setw(20)
        << r["source_change_detached_pct"].get<double>() << std::setw(12) << r["trainable"].get<std::int64_t>()
        << "\n";
    }
    *table = t.str();
  }
  return out;
}

}  // namespace gauntlet::harness
