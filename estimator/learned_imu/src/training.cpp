#include "gauntlet/estimator/learned_imu/training.h"

#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <random>

#include "gauntlet/core/error.h"
#include "network_impl.h"

namespace gauntlet::estimator::learned_imu {

namespace {

constexpr std::size_t kN = kWindowSamples;

// A sequence ready for training: its input as a (6, n) tensor and its labels
// computed on demand.
struct PreparedSequence {
  const ImuSequence* sequence = nullptr;
  torch::Tensor input;  // (6, n) float
  int head = 0;
};

std::vector<PreparedSequence> Prepare(const InertialNetwork& network, const std::vector<ImuSequence>& sequences,
                                      std::size_t min_samples) {
  std::vector<PreparedSequence> out;
  for (const ImuSequence& s : sequences) {
    if (s.samples.size() < min_samples) {
      throw InputError("learned IMU data: sequence '" + s.name + "' has " + std::to_string(s.samples.size()) +
                       " samples; training needs at least " + std::to_string(min_samples));
    }
    PreparedSequence p;
    p.sequence = &s;
    std::vector<float> input = SequenceInput(s);
    p.input = torch::from_blob(input.data(), {kChannels, static_cast<std::int64_t>(s.samples.size())}, torch::kFloat32)
                  .clone();
    p.head = network.HeadIndex(s.platform);
    out.push_back(std::move(p));
  }
  return out;
}

// Gaussian NLL of DESIGN §4 per window, averaged: ½ Σ_i (e_i² e^{-s_i} + s_i).
torch::Tensor NllLoss(const torch::Tensor& out, const torch::Tensor& label) {
  const torch::Tensor e = VelocityOf(out) - label;
  const torch::Tensor s = LogVarOf(out);
  return (0.5 * (e * e * torch::exp(-s) + s)).sum(1).mean();
}

torch::Tensor MseLoss(const torch::Tensor& out, const torch::Tensor& label) {
  const torch::Tensor e = VelocityOf(out) - label;
  return (e * e).sum(1).mean();
}

// Items of M windows: inputs (B, M, 6, N), labels (B, M, 3), heads (B).
struct Batch {
  torch::Tensor input, label, head;
};

Batch MakeBatch(const std::vector<PreparedSequence>& data, const std::vector<std::pair<std::size_t, std::size_t>>& items,
                int M) {
  std::vector<torch::Tensor> inputs;
  std::vector<float> labels;
  std::vector<std::int64_t> heads;
  for (const auto& [k, start] : items) {
    const PreparedSequence& p = data[k];
    inputs.push_back(p.input.narrow(1, static_cast<std::int64_t>(start), static_cast<std::int64_t>(M) * kWindowSamples)
                         .view({kChannels, M, kWindowSamples})
                         .permute({1, 0, 2}));
    for (int j = 0; j < M; ++j) {
      const Eigen::Vector3d v = WindowVelocityLabel(*p.sequence, start + static_cast<std::size_t>(j) * kN);
      for (int i = 0; i < 3; ++i) labels.push_back(static_cast<float>(v(i)));
    }
    heads.push_back(p.head);
  }
  Batch b;
  b.input = torch::stack(inputs).contiguous();
  const auto B = static_cast<std::int64_t>(items.size());
  b.label = torch::from_blob(labels.data(), {B, M, 3}, torch::kFloat32).clone();
  b.head = torch::tensor(heads, torch::kInt64);
  return b;
}

// Runs items through the network from a zero state: outputs (B, M, 6).
torch::Tensor Forward(const InertialNetwork::Impl& m, const Batch& b) {
  const std::int64_t B = b.input.size(0), M = b.input.size(1);
  const torch::Tensor features = m.Backbone(b.input.view({B * M, kChannels, kWindowSamples})).view({B, M, -1});
  torch::Tensor h = torch::zeros({B, m.config.hidden}), c = torch::zeros({B, m.config.hidden});
  std::vector<torch::Tensor> outs;
  for (std::int64_t j = 0; j < M; ++j) {
    m.Cell(features.select(1, j), h, c);
    outs.push_back(m.Heads(h, b.head));
  }
  return torch::stack(outs, 1);
}

// Augmentation in place: a yaw about body z for inputs (channels 0-1 and
// 3-4) and labels, one uniform bias per channel per item, white noise.
void Augment(Batch& b, const TrainOptions& o, std::mt19937_64& rng, at::Generator& gen) {
  const std::int64_t B = b.input.size(0);
  if (o.yaw_range_deg > 0.0) {
    const double range = o.yaw_range_deg * M_PI / 180.0;
    std::uniform_real_distribution<double> yaw(-range, range);
    std::vector<float> cs, sn;
    for (std::int64_t i = 0; i < B; ++i) {
      const double a = yaw(rng);
      cs.push_back(static_cast<float>(std::cos(a)));
      sn.push_back(static_cast<float>(std::sin(a)));
    }
    const torch::Tensor c = torch::tensor(cs), s = torch::tensor(sn);
    const auto rotate = [&](torch::Tensor& t, int axis_dim, int first, const std::vector<std::int64_t>& shape) {
      const torch::Tensor cc = c.view(shape), ss = s.view(shape);
      const torch::Tensor x = t.select(axis_dim, first).clone(), y = t.select(axis_dim, first + 1).clone();
      t.select(axis_dim, first).copy_(cc * x - ss * y);
      t.select(axis_dim, first + 1).copy_(ss * x + cc * y);
    };
    for (int first : {0, 3}) rotate(b.input, 2, first, {B, 1, 1});
    rotate(b.label, 2, 0, {B, 1});
  }
  const float bias_hw[kChannels] = {static_cast<float>(o.gyro_bias), static_cast<float>(o.gyro_bias),
                                    static_cast<float>(o.gyro_bias), static_cast<float>(o.accel_bias),
                                    static_cast<float>(o.accel_bias), static_cast<float>(o.accel_bias)};
  const float noise_sd[kChannels] = {static_cast<float>(o.gyro_noise), static_cast<float>(o.gyro_noise),
                                     static_cast<float>(o.gyro_noise), static_cast<float>(o.accel_noise),
                                     static_cast<float>(o.accel_noise), static_cast<float>(o.accel_noise)};
  const torch::Tensor hw = torch::from_blob(const_cast<float*>(bias_hw), {1, 1, kChannels, 1}, torch::kFloat32).clone();
  const torch::Tensor sd = torch::from_blob(const_cast<float*>(noise_sd), {1, 1, kChannels, 1}, torch::kFloat32).clone();
  b.input += (torch::rand({B, 1, kChannels, 1}, gen) * 2.0 - 1.0) * hw;
  b.input += torch::randn(b.input.sizes(), gen) * sd;
}

// Every non-overlapping run of M windows of every sequence, from sample 0.
std::vector<std::pair<std::size_t, std::size_t>> ValidationItems(const std::vector<PreparedSequence>& data, int M) {
  std::vector<std::pair<std::size_t, std::size_t>> items;
  const std::size_t span = static_cast<std::size_t>(M) * kN;
  for (std::size_t k = 0; k < data.size(); ++k) {
    const std::size_t n = data[k].sequence->samples.size();
    for (std::size_t start = 0; start + span < n; start += span) items.emplace_back(k, start);
  }
  return items;
}

double MeanMse(const InertialNetwork::Impl& m, const std::vector<PreparedSequence>& data, int M) {
  torch::NoGradGuard no_grad;
  const auto items = ValidationItems(data, M);
  double sum = 0.0;
  std::size_t count = 0;
  constexpr std::size_t kChunk = 64;
  for (std::size_t i = 0; i < items.size(); i += kChunk) {
    const std::vector<std::pair<std::size_t, std::size_t>> chunk(
        items.begin() + static_cast<std::ptrdiff_t>(i),
        items.begin() + static_cast<std::ptrdiff_t>(std::min(items.size(), i + kChunk)));
    const Batch b = MakeBatch(data, chunk, M);
    const torch::Tensor out = Forward(m, b).view({-1, 6});
    const torch::Tensor e = VelocityOf(out) - b.label.view({-1, 3});
    sum += (e * e).sum().item<double>();
    count += static_cast<std::size_t>(out.size(0));
  }
  return count == 0 ? std::numeric_limits<double>::quiet_NaN() : sum / static_cast<double>(count);
}

void FreezeAll(InertialNetwork::Impl& m) {
  for (Layer& l : m.layers) {
    for (torch::Tensor* t : {&l.weight, &l.bias, &l.lora_A, &l.lora_B}) {
      if (t->defined()) t->requires_grad_(false);
    }
  }
}

}  // namespace

double ValidationMse(InertialNetwork& network, const std::vector<ImuSequence>& sequences, int sequence_windows,
                     int threads) {
  torch::set_num_threads(std::max(1, threads));
  const auto data = Prepare(network, sequences, static_cast<std::size_t>(sequence_windows) * kN + 1);
  return MeanMse(network.impl(), data, sequence_windows);
}

TrainResult Train(InertialNetwork& network, const std::vector<ImuSequence>& train,
                  const std::vector<ImuSequence>& validation, const TrainOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  torch::set_num_threads(std::max(1, options.threads));
  const int M = options.sequence_windows;
  const std::size_t span = static_cast<std::size_t>(M) * kN;
  const auto data = Prepare(network, train, span + 1);
  const auto val = Prepare(network, validation, span + 1);
  if (data.empty()) throw InputError("learned IMU training: no training sequences");
  if (val.empty()) throw InputError("learned IMU training: no validation sequences");
  InertialNetwork::Impl& m = network.impl();

  // Items are drawn with probability proportional to each sequence's number of starts.
  std::vector<double> starts;
  for (const auto& p : data) starts.push_back(static_cast<double>(p.sequence->samples.size() - span));
  std::discrete_distribution<std::size_t> pick_sequence(starts.begin(), starts.end());
  std::mt19937_64 rng(options.seed);
  at::Generator gen = at::detail::createCPUGenerator(options.seed ^ 0x9e3779b97f4a7c15ULL);

  std::vector<torch::Tensor> params = m.SetTrainable(options.trainable);
  torch::optim::Adam adam(params, torch::optim::AdamOptions(options.learning_rate));

  TrainResult result;
  result.initial_val_mse = MeanMse(m, val, M);
  result.best_val_mse = result.initial_val_mse;
  std::vector<torch::Tensor> best = m.Snapshot();
  double loss_sum = 0.0;
  int loss_count = 0;
  for (int step = 1; step <= options.steps; ++step) {
    std::vector<std::pair<std::size_t, std::size_t>> items;
    for (int i = 0; i < options.batch; ++i) {
      const std::size_t k = pick_sequence(rng);
      std::uniform_int_distribution<std::size_t> start(0, data[k].sequence->samples.size() - span - 1);
      items.emplace_back(k, start(rng));
    }
    Batch b = MakeBatch(data, items, M);
    Augment(b, options, rng, gen);
    const torch::Tensor out = Forward(m, b).view({-1, 6});
    const torch::Tensor label = b.label.view({-1, 3});
    const torch::Tensor loss = step <= options.mse_steps ? MseLoss(out, label) : NllLoss(out, label);
    adam.zero_grad();
    loss.backward();
    adam.step();
    loss_sum += loss.item<double>();
    ++loss_count;
    if (step % options.validate_every == 0 || step == options.steps) {
      const double mse = MeanMse(m, val, M);
      result.steps.push_back(step);
      result.train_loss.push_back(loss_sum / loss_count);
      result.val_mse.push_back(mse);
      if (mse < result.best_val_mse) {
        result.best_val_mse = mse;
        result.best_step = step;
        best = m.Snapshot();
      }
      if (options.on_validation) options.on_validation(step, loss_sum / loss_count, mse);
      loss_sum = 0.0;
      loss_count = 0;
    }
  }
  m.Restore(best);
  FreezeAll(m);
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return result;
}

std::vector<WindowEstimate> StreamSequence(InertialNetwork& network, const ImuSequence& sequence) {
  const int head = network.HeadIndex(sequence.platform);
  const std::vector<float> input = SequenceInput(sequence);
  const std::size_t n = sequence.samples.size();
  std::vector<float> window(static_cast<std::size_t>(kChannels) * kN);
  std::vector<WindowEstimate> out;
  network.ResetState();
  for (std::size_t a = 0; a + kN < n; a += kN) {
    for (int c = 0; c < kChannels; ++c) {
      std::copy_n(input.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(c) * n + a), kN,
                  window.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(c) * kN));
    }
    WindowEstimate w;
    w.first_sample = a;
    w.prediction = network.Step(window.data(), head);
    w.label = WindowVelocityLabel(sequence, a);
    out.push_back(w);
  }
  return out;
}

SequenceFigures FiguresOf(const ImuSequence& sequence, const std::vector<WindowEstimate>& windows) {
  SequenceFigures f;
  f.sequence = sequence.name;
  f.platform = sequence.platform;
  f.windows = windows.size();
  if (windows.empty()) return f;
  Eigen::Vector3d p = sequence.samples[windows.front().first_sample].p_WB;
  double sq_v = 0.0, sq_p = 0.0;
  for (const WindowEstimate& w : windows) {
    const SequenceSample& a = sequence.samples[w.first_sample];
    const SequenceSample& b = sequence.samples[w.first_sample + kN];
    const double T = ToSeconds(b.t - a.t);
    p += a.q_WB_est.toRotationMatrix() * w.prediction.v_B * T;
    sq_v += (w.prediction.v_B - w.label).squaredNorm();
    const double e = (p - b.p_WB).norm();
    sq_p += e * e;
    f.distance_m += (b.p_WB - a.p_WB).norm();
    f.duration_s += T;
    f.end_error_m = e;
  }
  const auto n = static_cast<double>(windows.size());
  f.velocity_rmse_mps = std::sqrt(sq_v / n);
  f.ate_m = std::sqrt(sq_p / n);
  f.drift_pct = f.distance_m > 0.0 ? 100.0 * f.end_error_m / f.distance_m : 0.0;
  return f;
}

SequenceFigures EvaluateSequence(InertialNetwork& network, const ImuSequence& sequence) {
  return FiguresOf(sequence, StreamSequence(network, sequence));
}

SequenceFigures EvaluateConstantVelocity(const ImuSequence& sequence, const Eigen::Vector3d& v_B) {
  std::vector<WindowEstimate> windows;
  for (std::size_t a = 0; a + kN < sequence.samples.size(); a += kN) {
    WindowEstimate w;
    w.first_sample = a;
    w.prediction.v_B = v_B;
    w.label = WindowVelocityLabel(sequence, a);
    windows.push_back(w);
  }
  return FiguresOf(sequence, windows);
}

Eigen::Vector3d MeanWindowVelocity(const std::vector<ImuSequence>& sequences) {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  std::size_t n = 0;
  for (const ImuSequence& s : sequences) {
    for (std::size_t a = 0; a + kN < s.samples.size(); a += kN) {
      sum += WindowVelocityLabel(s, a);
      ++n;
    }
  }
  return n == 0 ? sum : Eigen::Vector3d(sum / static_cast<double>(n));
}

// One recorded window for adaptation.
struct AdaptItem {
  torch::Tensor window;  // (6, N)
  torch::Tensor h, c;    // (1, H) state the window was streamed from
  std::int64_t head = 0;
  torch::Tensor label;   // (3)
};

struct OnlineAdapter::Impl {
  InertialNetwork* network = nullptr;
  std::vector<torch::Tensor> params;
  std::unique_ptr<torch::optim::Adam> adam;
  std::deque<AdaptItem> items;
  std::size_t capacity = 0;
};

OnlineAdapter::OnlineAdapter(InertialNetwork& network, TrainableSet set, double learning_rate, std::size_t capacity)
    : impl_(std::make_unique<Impl>()) {
  if (set == TrainableSet::kLora && !network.has_lora()) {
    throw InputError("online adaptation: TrainableSet::kLora needs adapters (AddLora) first");
  }
  impl_->network = &network;
  impl_->params = network.impl().SetTrainable(set);
  impl_->adam = std::make_unique<torch::optim::Adam>(impl_->params, torch::optim::AdamOptions(learning_rate));
  impl_->capacity = std::max<std::size_t>(1, capacity);
}

OnlineAdapter::~OnlineAdapter() = default;

void OnlineAdapter::Record(const float* window, int head, const Eigen::Vector3d& label) {
  const InertialNetwork::Impl& m = impl_->network->impl();
  AdaptItem item;
  item.window = torch::from_blob(const_cast<float*>(window), {kChannels, kWindowSamples}, torch::kFloat32).clone();
  item.h = m.h_in.detach().clone();
  item.c = m.c_in.detach().clone();
  item.head = head;
  item.label = torch::tensor({static_cast<float>(label.x()), static_cast<float>(label.y()), static_cast<float>(label.z())});
  impl_->items.push_back(std::move(item));
  while (impl_->items.size() > impl_->capacity) impl_->items.pop_front();
}

std::size_t OnlineAdapter::size() const { return impl_->items.size(); }

double OnlineAdapter::Step(int batch) {
  if (impl_->items.empty()) throw RunError("online adaptation: no recorded windows");
  const std::size_t n = std::min(impl_->items.size(), static_cast<std::size_t>(std::max(1, batch)));
  std::vector<torch::Tensor> windows, hs, cs, labels;
  std::vector<std::int64_t> heads;
  for (std::size_t i = impl_->items.size() - n; i < impl_->items.size(); ++i) {
    const AdaptItem& it = impl_->items[i];
    windows.push_back(it.window);
    hs.push_back(it.h);
    cs.push_back(it.c);
    labels.push_back(it.label);
    heads.push_back(it.head);
  }
  const InertialNetwork::Impl& m = impl_->network->impl();
  torch::Tensor h = torch::cat(hs), c = torch::cat(cs);
  m.Cell(m.Backbone(torch::stack(windows)), h, c);
  const torch::Tensor out = m.Heads(h, torch::tensor(heads, torch::kInt64));
  const torch::Tensor loss = NllLoss(out, torch::stack(labels));
  impl_->adam->zero_grad();
  loss.backward();
  impl_->adam->step();
  return loss.item<double>();
}

}  // namespace gauntlet::estimator::learned_imu
