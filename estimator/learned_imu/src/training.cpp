#include "gauntlet/estimator/learned_imu/training.h"

#include <array>
#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <random>
#include <string>

#include "gauntlet/core/error.h"
#include "network_impl.h"

namespace gauntlet::estimator::learned_imu {

namespace {

constexpr std::size_t kN = kWindowSamples;

// A sequence ready for training: its input as a (kChannels, n) tensor and its labels
// computed on demand.
struct PreparedSequence {
  const ImuSequence* sequence = nullptr;
  torch::Tensor input;  // (kChannels, n) float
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

// The NLL phase's loss with the mean held by the MSE: `out` carries the
// velocity from the network and the log-variance from the heads applied to
// the detached LSTM state (Forward with detach_variance), and the NLL sees
// the velocity detached. So the NLL trains the heads' variance rows only;
// the MSE keeps training everything that makes the velocity.
torch::Tensor HeldMeanNllLoss(const torch::Tensor& out, const torch::Tensor& label) {
  const torch::Tensor e = VelocityOf(out).detach() - label;
  const torch::Tensor s = LogVarOf(out);
  const torch::Tensor ev = VelocityOf(out) - label;
  return (0.5 * (e * e * torch::exp(-s) + s)).sum(1).mean() + (ev * ev).sum(1).mean();
}

torch::Tensor MseLoss(const torch::Tensor& out, const torch::Tensor& label) {
  const torch::Tensor e = VelocityOf(out) - label;
  return (e * e).sum(1).mean();
}

// Items of M windows: inputs (B, M, kChannels, N), labels (B, M, 3), heads (B).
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

// Runs items through the network from the state (h, c), which it then
// replaces: outputs (B, M, 6). With detach_variance the log-variance half
// comes from the heads applied to the detached state, so that no gradient
// of it reaches the LSTM or the backbone.
torch::Tensor Forward(const InertialNetwork::Impl& m, const Batch& b, torch::Tensor& h, torch::Tensor& c,
                      bool detach_variance = false) {
  const std::int64_t B = b.input.size(0), M = b.input.size(1);
  const torch::Tensor features = m.Backbone(b.input.view({B * M, kChannels, kWindowSamples})).view({B, M, -1});
  std::vector<torch::Tensor> outs;
  for (std::int64_t j = 0; j < M; ++j) {
    m.Cell(features.select(1, j), h, c);
    torch::Tensor out = m.Heads(h, b.head);
    if (detach_variance) out = torch::cat({out.narrow(1, 0, 3), m.Heads(h.detach(), b.head).narrow(1, 3, 3)}, 1);
    outs.push_back(out);
  }
  return torch::stack(outs, 1);
}

// One stream of the stateful training: it walks one sequence from near its
// start, M windows a step, its LSTM state carried from step to step (and
// detached: truncated back-propagation through time), as the estimator
// streams on line. Its augmentation (yaw, bias) is fixed for the walk.
struct Stream {
  std::size_t sequence = 0;
  std::size_t next = 0;  // first sample of the next step's windows
  float cos_yaw = 1.0f, sin_yaw = 0.0f;
  std::array<float, kChannels> bias{};
  torch::Tensor h, c;  // (1, H)
};

// Augmentation in place: each item's yaw about body z for inputs (channels
// 0-1, 3-4 and 6-7) and labels, its bias on the rates and accelerations, and
// white noise on them (the gravity direction is the estimator's, unchanged).
void Augment(Batch& b, const std::vector<Stream>& streams, const TrainOptions& o, at::Generator& gen) {
  const std::int64_t B = b.input.size(0);
  std::vector<float> cs, sn, bias;
  for (const Stream& s : streams) {
    cs.push_back(s.cos_yaw);
    sn.push_back(s.sin_yaw);
    bias.insert(bias.end(), s.bias.begin(), s.bias.end());
  }
  const torch::Tensor c = torch::tensor(cs), sv = torch::tensor(sn);
  const auto rotate = [&](torch::Tensor& t, int first, const std::vector<std::int64_t>& shape) {
    const torch::Tensor cc = c.view(shape), ss = sv.view(shape);
    const torch::Tensor x = t.select(2, first).clone(), y = t.select(2, first + 1).clone();
    t.select(2, first).copy_(cc * x - ss * y);
    t.select(2, first + 1).copy_(ss * x + cc * y);
  };
  for (int first : {0, 3, 6}) rotate(b.input, first, {B, 1, 1});
  rotate(b.label, 0, {B, 1});
  b.input += torch::from_blob(bias.data(), {B, 1, kChannels, 1}, torch::kFloat32).clone();
  const float noise_sd[kChannels] = {static_cast<float>(o.gyro_noise), static_cast<float>(o.gyro_noise),
                                     static_cast<float>(o.gyro_noise), static_cast<float>(o.accel_noise),
                                     static_cast<float>(o.accel_noise), static_cast<float>(o.accel_noise),
                                     0.0f,
                                     0.0f,
                                     0.0f};
  const torch::Tensor sd = torch::from_blob(const_cast<float*>(noise_sd), {1, 1, kChannels, 1}, torch::kFloat32).clone();
  b.input += torch::randn(b.input.sizes(), gen) * sd;
}

// The velocity MSE of every window of every sequence, each streamed whole
// from a zero state at its first sample (as on line); no augmentation.
double StreamMse(const InertialNetwork::Impl& m, const std::vector<PreparedSequence>& data) {
  torch::NoGradGuard no_grad;
  double sum = 0.0;
  std::size_t count = 0;
  for (const PreparedSequence& p : data) {
    const std::size_t n = p.sequence->samples.size();
    const std::int64_t J = static_cast<std::int64_t>((n - 1) / kN);
    if (J == 0) continue;
    // The backbone has no state: all windows at once; the LSTM in order.
    const torch::Tensor windows =
        p.input.narrow(1, 0, J * kWindowSamples).view({kChannels, J, kWindowSamples}).permute({1, 0, 2}).contiguous();
    const torch::Tensor features = m.Backbone(windows);
    torch::Tensor h = torch::zeros({1, m.config.hidden}), c = torch::zeros({1, m.config.hidden});
    for (std::int64_t j = 0; j < J; ++j) {
      m.Cell(features.narrow(0, j, 1), h, c);
      const torch::Tensor v = VelocityOf(m.Head(h, p.head));
      const Eigen::Vector3d label = WindowVelocityLabel(*p.sequence, static_cast<std::size_t>(j) * kN);
      for (int i = 0; i < 3; ++i) {
        const double e = v[0][i].item<double>() - label(i);
        sum += e * e;
      }
      ++count;
    }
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

double ValidationMse(InertialNetwork& network, const std::vector<ImuSequence>& sequences, int threads) {
  torch::set_num_threads(std::max(1, threads));
  const auto data = Prepare(network, sequences, kN + 1);
  return StreamMse(network.impl(), data);
}

TrainResult Train(InertialNetwork& network, const std::vector<ImuSequence>& train,
                  const std::vector<ImuSequence>& validation, const TrainOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const auto require = [](bool ok, const std::string& what) {
    if (!ok) throw InputError("learned IMU training: " + what);
  };
  require(options.steps >= 1, "steps = " + std::to_string(options.steps) + ": must be >= 1");
  require(options.batch >= 1, "batch = " + std::to_string(options.batch) + ": must be >= 1");
  require(options.sequence_windows >= 1,
          "sequence_windows = " + std::to_string(options.sequence_windows) + ": must be >= 1");
  require(options.validate_every >= 1, "validate_every = " + std::to_string(options.validate_every) + ": must be >= 1");
  require(options.mse_steps >= 0, "mse_steps = " + std::to_string(options.mse_steps) + ": must be >= 0");
  require(std::isfinite(options.learning_rate) && options.learning_rate > 0.0,
          "learning_rate = " + std::to_string(options.learning_rate) + ": must be a finite number > 0");
  torch::set_num_threads(std::max(1, options.threads));
  const int M = options.sequence_windows;
  const std::size_t span = static_cast<std::size_t>(M) * kN;
  // A stream starts within its sequence's first window and takes M windows a step.
  const auto data = Prepare(network, train, span + kN + 1);
  const auto val = Prepare(network, validation, kN + 1);
  if (data.empty()) throw InputError("learned IMU training: no training sequences");
  if (val.empty()) throw InputError("learned IMU training: no validation sequences");
  InertialNetwork::Impl& m = network.impl();
  const int H = m.config.hidden;

  // Streams pick sequences in proportion to their length, within their
  // platform when the platforms are balanced (each platform's total weight 1).
  std::map<std::string, double> platform_length;
  for (const auto& p : data) platform_length[p.sequence->platform] += static_cast<double>(p.sequence->samples.size());
  std::vector<double> lengths;
  for (const auto& p : data) {
    const double n = static_cast<double>(p.sequence->samples.size());
    lengths.push_back(options.balance_platforms ? n / platform_length[p.sequence->platform] : n);
  }
  std::discrete_distribution<std::size_t> pick_sequence(lengths.begin(), lengths.end());
  std::mt19937_64 rng(options.seed);
  at::Generator gen = at::detail::createCPUGenerator(options.seed ^ 0x9e3779b97f4a7c15ULL);
  const double yaw_range = options.yaw_range_deg * M_PI / 180.0;
  const auto start_stream = [&](Stream& s) {
    s.sequence = pick_sequence(rng);
    s.next = std::uniform_int_distribution<std::size_t>(0, kN - 1)(rng);
    const double yaw = yaw_range > 0.0 ? std::uniform_real_distribution<double>(-yaw_range, yaw_range)(rng) : 0.0;
    s.cos_yaw = static_cast<float>(std::cos(yaw));
    s.sin_yaw = static_cast<float>(std::sin(yaw));
    for (int ch = 0; ch < kChannels; ++ch) {
      const double half = ch < 3 ? options.gyro_bias : ch < 6 ? options.accel_bias : 0.0;
      s.bias[static_cast<std::size_t>(ch)] =
          half > 0.0 ? static_cast<float>(std::uniform_real_distribution<double>(-half, half)(rng)) : 0.0f;
    }
    s.h = torch::zeros({1, H});
    s.c = torch::zeros({1, H});
  };
  std::vector<Stream> streams(static_cast<std::size_t>(options.batch));
  for (Stream& s : streams) start_stream(s);

  std::vector<torch::Tensor> params = m.SetTrainable(options.trainable);
  torch::optim::Adam adam(params, torch::optim::AdamOptions(options.learning_rate));
  const bool has_nll = options.mse_steps < options.steps;

  TrainResult result;
  result.initial_val_mse = StreamMse(m, val);
  result.best_val_mse = result.initial_val_mse;
  std::vector<torch::Tensor> best = m.Snapshot();
  double loss_sum = 0.0;
  int loss_count = 0;
  for (int step = 1; step <= options.steps; ++step) {
    std::vector<std::pair<std::size_t, std::size_t>> items;
    for (Stream& s : streams) {
      if (s.next + span + 1 > data[s.sequence].sequence->samples.size()) start_stream(s);
      items.emplace_back(s.sequence, s.next);
    }
    if (step == options.mse_steps + 1) {
      // The NLL phase: a smaller step, and the selection starts afresh so
      // that the kept weights have a trained variance.
      for (auto& group : adam.param_groups()) {
        static_cast<torch::optim::AdamOptions&>(group.options()).lr(options.learning_rate * options.nll_lr_scale);
      }
      result.best_val_mse = std::numeric_limits<double>::infinity();
    }
    Batch b = MakeBatch(data, items, M);
    Augment(b, streams, options, gen);
    std::vector<torch::Tensor> hs, cs;
    for (const Stream& s : streams) {
      hs.push_back(s.h);
      cs.push_back(s.c);
    }
    torch::Tensor h = torch::cat(hs), c = torch::cat(cs);
    const bool held_mean = step > options.mse_steps && !options.nll_trains_mean;
    const torch::Tensor out = Forward(m, b, h, c, held_mean).view({-1, 6});
    const torch::Tensor label = b.label.view({-1, 3});
    const torch::Tensor loss = step <= options.mse_steps ? MseLoss(out, label)
                               : options.nll_trains_mean ? NllLoss(out, label)
                                                         : HeldMeanNllLoss(out, label);
    adam.zero_grad();
    loss.backward();
    adam.step();
    for (std::size_t i = 0; i < streams.size(); ++i) {
      const auto row = static_cast<std::int64_t>(i);
      streams[i].h = h.narrow(0, row, 1).detach().clone();
      streams[i].c = c.narrow(0, row, 1).detach().clone();
      streams[i].next += span;
    }
    loss_sum += loss.item<double>();
    ++loss_count;
    if (step % options.validate_every == 0 || step == options.steps) {
      const double mse = StreamMse(m, val);
      result.steps.push_back(step);
      result.train_loss.push_back(loss_sum / loss_count);
      result.val_mse.push_back(mse);
      if (mse < result.best_val_mse && (!has_nll || step > options.mse_steps)) {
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

std::vector<WindowEstimate> StreamSequence(InertialNetwork& network, const ImuSequence& sequence, int head_index,
                                           OnlineAdapter* record) {
  const int head = head_index >= 0 ? head_index : network.HeadIndex(sequence.platform);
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
    if (record != nullptr) record->Record(window.data(), head, w.label);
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

SequenceFigures EvaluateSequence(InertialNetwork& network, const ImuSequence& sequence, int head_index) {
  return FiguresOf(sequence, StreamSequence(network, sequence, head_index));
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
  torch::Tensor window;  // (kChannels, N)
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
  std::mt19937_64 rng;
};

OnlineAdapter::OnlineAdapter(InertialNetwork& network, TrainableSet set, double learning_rate, std::size_t capacity,
                             std::uint64_t seed)
    : impl_(std::make_unique<Impl>()) {
  impl_->rng.seed(seed);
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
  const std::size_t size = impl_->items.size();
  const std::size_t n = std::min(size, static_cast<std::size_t>(std::max(1, batch)));
  // Every window when they fit in the batch, else a uniform draw of `batch`
  // distinct ones (a partial Fisher-Yates shuffle of the indices).
  std::vector<std::size_t> order(size);
  for (std::size_t i = 0; i < size; ++i) order[i] = i;
  for (std::size_t i = 0; i < n && n < size; ++i) {
    std::swap(order[i], order[std::uniform_int_distribution<std::size_t>(i, size - 1)(impl_->rng)]);
  }
  std::vector<torch::Tensor> windows, hs, cs, labels;
  std::vector<std::int64_t> heads;
  for (std::size_t k = 0; k < n; ++k) {
    const AdaptItem& it = impl_->items[order[k]];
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
