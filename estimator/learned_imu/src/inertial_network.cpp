#include "gauntlet/estimator/learned_imu/inertial_network.h"

#include <algorithm>
#include <cmath>

#include "gauntlet/core/error.h"
#include "network_impl.h"

namespace gauntlet::estimator::learned_imu {

namespace {

// PyTorch's default initialisation of linear and convolution layers: weight
// and bias uniform in ±1/√fan_in.
Layer MakeLayer(const std::string& name, std::vector<std::int64_t> shape, bool with_bias, at::Generator& gen) {
  std::int64_t fan_in = 1;
  for (std::size_t i = 1; i < shape.size(); ++i) fan_in *= shape[i];
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  Layer l;
  l.name = name;
  l.weight = (torch::rand(shape, gen) * 2.0 - 1.0) * bound;
  if (with_bias) l.bias = (torch::rand({shape[0]}, gen) * 2.0 - 1.0) * bound;
  return l;
}

Layer MakeConv(const std::string& name, int in, int out, int kernel, int stride, at::Generator& gen) {
  Layer l = MakeLayer(name, {out, in, kernel}, true, gen);
  l.stride = stride;
  l.padding = kernel / 2;
  return l;
}

std::string JoinHeads(const std::vector<std::string>& heads) {
  std::string s;
  for (const auto& h : heads) s += (s.empty() ? "" : ",") + h;
  return s;
}

std::vector<std::string> SplitHeads(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const auto comma = s.find(',', start);
    const auto end = comma == std::string::npos ? s.size() : comma;
    if (end > start) out.push_back(s.substr(start, end - start));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return out;
}

}  // namespace

void SetComputeThreads(int threads) { torch::set_num_threads(std::max(1, threads)); }

torch::Tensor Layer::Effective() const {
  if (!lora_A.defined()) return weight;
  return weight + (lora_scale * torch::mm(lora_B, lora_A)).view(weight.sizes());
}

torch::Tensor Layer::Forward(const torch::Tensor& x) const {
  const torch::Tensor w = Effective();
  if (is_conv()) return torch::conv1d(x, w, bias, stride, padding);
  return torch::linear(x, w, bias);
}

torch::Tensor ScaleInput(const torch::Tensor& x) {
  static const torch::Tensor scale = torch::tensor({1.0f, 1.0f, 1.0f, 0.25f, 0.25f, 0.25f, 1.0f, 1.0f, 1.0f}).view({1, kChannels, 1});
  return x * scale;
}

torch::Tensor VelocityOf(const torch::Tensor& out) { return out.narrow(1, 0, 3); }
torch::Tensor LogVarOf(const torch::Tensor& out) { return out.narrow(1, 3, 3).clamp(-9.0, 6.0); }

InertialNetwork::Impl::Impl(const NetworkConfig& cfg) : config(cfg) {
  if (config.channels < 1 || config.hidden < 1) throw InputError("inertial network: channels and hidden must be >= 1");
  if (config.heads.empty()) throw InputError("inertial network: needs at least one head (platform)");
  at::Generator gen = at::detail::createCPUGenerator(config.seed);
  const int C = config.channels, H = config.hidden;
  stem = static_cast<int>(layers.size());
  layers.push_back(MakeConv("stem", kChannels, C, 7, 2, gen));
  const int widths[3][3] = {{C, C, 1}, {C, 2 * C, 2}, {2 * C, 2 * C, 2}};
  for (int b = 0; b < 3; ++b) {
    const auto [in, out, stride] = std::tuple{widths[b][0], widths[b][1], widths[b][2]};
    const std::string prefix = "block" + std::to_string(b + 1);
    Block block;
    block.conv1 = static_cast<int>(layers.size());
    layers.push_back(MakeConv(prefix + ".conv1", in, out, 3, stride, gen));
    block.conv2 = static_cast<int>(layers.size());
    layers.push_back(MakeConv(prefix + ".conv2", out, out, 3, 1, gen));
    if (in != out || stride != 1) {
      block.projection = static_cast<int>(layers.size());
      layers.push_back(MakeConv(prefix + ".projection", in, out, 1, stride, gen));
    }
    blocks.push_back(block);
  }
  lstm_ih = static_cast<int>(layers.size());
  layers.push_back(MakeLayer("lstm.ih", {4 * H, 2 * C}, true, gen));
  lstm_hh = static_cast<int>(layers.size());
  layers.push_back(MakeLayer("lstm.hh", {4 * H, H}, false, gen));
  for (const auto& platform : config.heads) {
    heads.push_back(static_cast<int>(layers.size()));
    layers.push_back(MakeLayer("head." + platform, {6, H}, true, gen));
  }
  h = torch::zeros({1, H});
  c = torch::zeros({1, H});
  h_in = h;
  c_in = c;
}

torch::Tensor InertialNetwork::Impl::Backbone(const torch::Tensor& x) const {
  torch::Tensor y = torch::relu(layers[static_cast<std::size_t>(stem)].Forward(ScaleInput(x)));
  for (const Block& b : blocks) {
    torch::Tensor z = torch::relu(layers[static_cast<std::size_t>(b.conv1)].Forward(y));
    z = layers[static_cast<std::size_t>(b.conv2)].Forward(z);
    const torch::Tensor skip = b.projection < 0 ? y : layers[static_cast<std::size_t>(b.projection)].Forward(y);
    y = torch::relu(z + skip);
  }
  return y.mean(2);
}

void InertialNetwork::Impl::Cell(const torch::Tensor& x, torch::Tensor& h_state, torch::Tensor& c_state) const {
  const torch::Tensor gates =
      layers[static_cast<std::size_t>(lstm_ih)].Forward(x) + layers[static_cast<std::size_t>(lstm_hh)].Forward(h_state);
  const auto g = gates.chunk(4, 1);
  const torch::Tensor i = torch::sigmoid(g[0]), f = torch::sigmoid(g[1]), cand = torch::tanh(g[2]),
                      o = torch::sigmoid(g[3]);
  c_state = f * c_state + i * cand;
  h_state = o * torch::tanh(c_state);
}

torch::Tensor InertialNetwork::Impl::Head(const torch::Tensor& hidden, int head) const {
  return layers[static_cast<std::size_t>(heads[static_cast<std::size_t>(head)])].Forward(hidden);
}

torch::Tensor InertialNetwork::Impl::Heads(const torch::Tensor& hidden, const torch::Tensor& head_index) const {
  if (heads.size() == 1) return Head(hidden, 0);
  std::vector<torch::Tensor> all;
  for (std::size_t k = 0; k < heads.size(); ++k) all.push_back(Head(hidden, static_cast<int>(k)));
  const torch::Tensor stacked = torch::stack(all, 1);  // (batch, heads, 6)
  const torch::Tensor index = head_index.view({-1, 1, 1}).expand({hidden.size(0), 1, 6});
  return stacked.gather(1, index).squeeze(1);
}

std::vector<torch::Tensor> InertialNetwork::Impl::SetTrainable(TrainableSet set) {
  std::vector<torch::Tensor> params;
  for (Layer& l : layers) {
    const bool base = set == TrainableSet::kAll;
    l.weight.requires_grad_(base);
    if (base) params.push_back(l.weight);
    if (l.bias.defined()) {
      l.bias.requires_grad_(base);
      if (base) params.push_back(l.bias);
    }
    if (l.lora_A.defined()) {
      l.lora_A.requires_grad_(true);
      l.lora_B.requires_grad_(true);
      params.push_back(l.lora_A);
      params.push_back(l.lora_B);
    }
  }
  return params;
}

std::vector<torch::Tensor> InertialNetwork::Impl::Snapshot() const {
  torch::NoGradGuard no_grad;
  std::vector<torch::Tensor> out;
  for (const Layer& l : layers) {
    for (const torch::Tensor* t : {&l.weight, &l.bias, &l.lora_A, &l.lora_B}) {
      out.push_back(t->defined() ? t->detach().clone() : torch::Tensor());
    }
  }
  return out;
}

void InertialNetwork::Impl::Restore(const std::vector<torch::Tensor>& snapshot) {
  torch::NoGradGuard no_grad;
  std::size_t k = 0;
  for (Layer& l : layers) {
    for (torch::Tensor* t : {&l.weight, &l.bias, &l.lora_A, &l.lora_B}) {
      if (t->defined()) t->copy_(snapshot[k]);
      ++k;
    }
  }
}

std::unique_ptr<InertialNetwork::Impl> InertialNetwork::Impl::Clone() const {
  auto copy = std::make_unique<Impl>(*this);
  torch::NoGradGuard no_grad;
  for (Layer& l : copy->layers) {
    for (torch::Tensor* t : {&l.weight, &l.bias, &l.lora_A, &l.lora_B}) {
      if (t->defined()) *t = t->detach().clone();
    }
  }
  copy->h = h.clone();
  copy->c = c.clone();
  copy->h_in = h_in.clone();
  copy->c_in = c_in.clone();
  return copy;
}

InertialNetwork::InertialNetwork(const NetworkConfig& config) : impl_(std::make_unique<Impl>(config)) {}
InertialNetwork::InertialNetwork(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
InertialNetwork::~InertialNetwork() = default;
InertialNetwork::InertialNetwork(InertialNetwork&&) noexcept = default;
InertialNetwork& InertialNetwork::operator=(InertialNetwork&&) noexcept = default;

InertialNetwork InertialNetwork::Clone() const { return InertialNetwork(impl_->Clone()); }
const NetworkConfig& InertialNetwork::config() const { return impl_->config; }
InertialNetwork::Impl& InertialNetwork::impl() { return *impl_; }
const InertialNetwork::Impl& InertialNetwork::impl() const { return *impl_; }

int InertialNetwork::HeadIndex(const std::string& platform) const {
  const auto& heads = impl_->config.heads;
  for (std::size_t k = 0; k < heads.size(); ++k) {
    if (heads[k] == platform) return static_cast<int>(k);
  }
  throw InputError("inertial network: no head for platform '" + platform + "' (heads: " + JoinHeads(heads) + ")");
}

void InertialNetwork::AddLora(int rank, double alpha, std::uint64_t seed) {
  if (rank < 1) throw InputError("inertial network: LoRA rank must be >= 1, got " + std::to_string(rank));
  at::Generator gen = at::detail::createCPUGenerator(seed);
  torch::NoGradGuard no_grad;
  for (Layer& l : impl_->layers) {
    const std::int64_t d = l.weight.size(0), k = l.weight.numel() / d;
    l.lora_A = torch::randn({rank, k}, gen) / std::sqrt(static_cast<double>(k));
    l.lora_B = torch::zeros({d, rank});
    l.lora_scale = alpha / rank;
  }
  impl_->lora_rank = rank;
  impl_->lora_alpha = alpha;
}

bool InertialNetwork::has_lora() const { return impl_->lora_rank > 0; }

void InertialNetwork::MergeLora() {
  torch::NoGradGuard no_grad;
  for (Layer& l : impl_->layers) {
    if (l.lora_A.defined()) l.weight = l.Effective().detach().clone();
  }
  RemoveLora();
}

void InertialNetwork::RemoveLora() {
  for (Layer& l : impl_->layers) {
    l.lora_A = torch::Tensor();
    l.lora_B = torch::Tensor();
    l.lora_scale = 0.0;
  }
  impl_->lora_rank = 0;
  impl_->lora_alpha = 0.0;
}

std::int64_t InertialNetwork::TrainableCount(TrainableSet set) const {
  std::int64_t n = 0;
  for (const Layer& l : impl_->layers) {
    if (set == TrainableSet::kAll) n += l.weight.numel() + (l.bias.defined() ? l.bias.numel() : 0);
    if (l.lora_A.defined()) n += l.lora_A.numel() + l.lora_B.numel();
  }
  return n;
}

std::int64_t InertialNetwork::ParameterCount() const {
  std::int64_t n = 0;
  for (const Layer& l : impl_->layers) {
    for (const torch::Tensor* t : {&l.weight, &l.bias, &l.lora_A, &l.lora_B}) {
      if (t->defined()) n += t->numel();
    }
  }
  return n;
}

std::vector<float> InertialNetwork::BaseWeights() const {
  std::vector<float> out;
  for (const Layer& l : impl_->layers) {
    for (const torch::Tensor* t : {&l.weight, &l.bias}) {
      if (!t->defined()) continue;
      const torch::Tensor flat = t->detach().contiguous().view(-1);
      const float* p = flat.data_ptr<float>();
      out.insert(out.end(), p, p + flat.numel());
    }
  }
  return out;
}

VelocityPrediction InertialNetwork::Step(const float* window, int head) {
  torch::NoGradGuard no_grad;
  Impl& m = *impl_;
  // from_blob does not copy: the caller's window lives through this call.
  const torch::Tensor x =
      torch::from_blob(const_cast<float*>(window), {1, kChannels, kWindowSamples}, torch::kFloat32);
  m.h_in = m.h;
  m.c_in = m.c;
  torch::Tensor h = m.h, c = m.c;
  m.Cell(m.Backbone(x), h, c);
  m.h = h;
  m.c = c;
  const torch::Tensor out = m.Head(h, head);
  const torch::Tensor v = VelocityOf(out), lv = LogVarOf(out);
  VelocityPrediction p;
  for (int i = 0; i < 3; ++i) {
    p.v_B(i) = v[0][i].item<float>();
    p.log_var(i) = lv[0][i].item<float>();
  }
  return p;
}

void InertialNetwork::ResetState() {
  impl_->h = torch::zeros({1, impl_->config.hidden});
  impl_->c = torch::zeros({1, impl_->config.hidden});
  impl_->h_in = impl_->h;
  impl_->c_in = impl_->c;
}

void InertialNetwork::Save(const std::filesystem::path& path) const {
  torch::serialize::OutputArchive archive;
  const Impl& m = *impl_;
  archive.write("format", c10::IValue(std::string("gauntlet.inertial_network/2")));
  archive.write("channels", c10::IValue(static_cast<std::int64_t>(m.config.channels)));
  archive.write("hidden", c10::IValue(static_cast<std::int64_t>(m.config.hidden)));
  archive.write("heads", c10::IValue(JoinHeads(m.config.heads)));
  archive.write("seed", c10::IValue(static_cast<std::int64_t>(m.config.seed)));
  archive.write("lora_rank", c10::IValue(static_cast<std::int64_t>(m.lora_rank)));
  archive.write("lora_alpha", c10::IValue(m.lora_alpha));
  for (const Layer& l : m.layers) {
    archive.write(l.name + ".weight", l.weight.detach());
    if (l.bias.defined()) archive.write(l.name + ".bias", l.bias.detach());
    if (l.lora_A.defined()) {
      archive.write(l.name + ".lora_A", l.lora_A.detach());
      archive.write(l.name + ".lora_B", l.lora_B.detach());
    }
  }
  try {
    archive.save_to(path.string());
  } catch (const c10::Error& e) {
    throw RunError(path.string() + ": cannot be written (" + e.what_without_backtrace() + ")");
  }
}

InertialNetwork InertialNetwork::Load(const std::filesystem::path& path) {
  if (!std::filesystem::exists(path)) throw InputError(path.string() + ": no such file");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path.string());
    c10::IValue v;
    archive.read("format", v);
    if (!v.isString() || v.toStringRef() != "gauntlet.inertial_network/2") {
      throw InputError(path.string() + ": not a gauntlet.inertial_network/2 file");
    }
    NetworkConfig config;
    archive.read("channels", v);
    config.channels = static_cast<int>(v.toInt());
    archive.read("hidden", v);
    config.hidden = static_cast<int>(v.toInt());
    archive.read("heads", v);
    config.heads = SplitHeads(v.toStringRef());
    archive.read("seed", v);
    config.seed = static_cast<std::uint64_t>(v.toInt());
    auto impl = std::make_unique<Impl>(config);
    archive.read("lora_rank", v);
    impl->lora_rank = static_cast<int>(v.toInt());
    archive.read("lora_alpha", v);
    impl->lora_alpha = v.toDouble();
    const auto read = [&](const std::string& key, torch::Tensor& into, const torch::Tensor& like) {
      torch::Tensor t;
      archive.read(key, t);
      if (like.defined() && !t.sizes().equals(like.sizes())) {
        throw InputError(path.string() + ": " + key + " has the wrong shape for the configuration");
      }
      into = t.detach().clone();
    };
    for (Layer& l : impl->layers) {
      read(l.name + ".weight", l.weight, l.weight);
      if (l.bias.defined()) read(l.name + ".bias", l.bias, l.bias);
      if (impl->lora_rank > 0) {
        read(l.name + ".lora_A", l.lora_A, torch::Tensor());
        read(l.name + ".lora_B", l.lora_B, torch::Tensor());
        l.lora_scale = impl->lora_alpha / impl->lora_rank;
      }
    }
    return InertialNetwork(std::move(impl));
  } catch (const c10::Error& e) {
    throw InputError(path.string() + ": not a readable network file (" + e.what_without_backtrace() + ")");
  }
}

}  // namespace gauntlet::estimator::learned_imu
