#include "gauntlet/estimator/learned_inertial_engine.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "gauntlet/core/error.h"
#include "gauntlet/estimator/learned_imu/imu_sequence.h"
#include "gauntlet/estimator/learned_imu/inertial_network.h"
#include "gauntlet/estimator/learned_imu/training.h"

namespace gauntlet::estimator {

namespace li = learned_imu;

namespace {

void Require(bool ok, const std::string& path, const char* field, double value, const char* rule) {
  if (!ok) {
    std::ostringstream s;
    s << path << "." << field << " = " << value << ": " << rule;
    throw InputError(s.str());
  }
}

}  // namespace

void LearnedEngineParams::Validate(const std::string& path) const {
  Require(lora_rank >= 1 && lora_rank <= 64, path, "learned_lora_rank", lora_rank, "must be in [1, 64]");
  Require(lora_alpha > 0, path, "learned_lora_alpha", lora_alpha, "must be > 0");
  Require(learning_rate > 0 && learning_rate <= 1, path, "learned_learning_rate", learning_rate,
          "must be in (0, 1]");
  Require(batch >= 1, path, "learned_batch", batch, "must be >= 1");
  Require(min_windows >= 1, path, "learned_min_windows", min_windows, "must be >= 1");
  Require(capacity >= batch, path, "learned_capacity", capacity, "must be >= learned_batch");
}

LearnedInertialEngine::LearnedInertialEngine(const LearnedEngineParams& params, const EstimatorContext& context,
                                             const std::string& path)
    : params_(params), R_BI_(context.X_BI.linear()) {
  params_.Validate(path);
  if (std::abs(context.imu_rate_hz - li::kSampleRateHz) > 1e-9) {
    std::ostringstream s;
    s << path << ".learned_inertial: the learned inertial engine needs a " << li::kSampleRateHz
      << " Hz IMU (its windows are 1 s of 200 samples); the IMU runs at " << context.imu_rate_hz
      << " Hz (set learned_inertial: false, or sensors.imu.rate_hz: 200)";
    throw InputError(s.str());
  }
  std::filesystem::path model(params_.model);
  if (model.is_relative()) model = std::filesystem::path(GAUNTLET_SOURCE_ROOT) / model;
  network_ = std::make_unique<li::InertialNetwork>(li::InertialNetwork::Load(model));
  const std::string head = params_.head.empty() ? context.platform : params_.head;
  try {
    head_ = network_->HeadIndex(head);
  } catch (const InputError& e) {
    throw InputError(path + ".learned_head = \"" + params_.head + "\" (platform " + context.platform +
                     "): " + e.what() + "; set learned_head to one of them, or learned_inertial: false");
  }
  li::SetComputeThreads(1);
  if (params_.adapt) {
    network_->AddLora(params_.lora_rank, params_.lora_alpha, params_.seed);
    adapter_ = std::make_unique<li::OnlineAdapter>(*network_, li::TrainableSet::kLora, params_.learning_rate,
                                                   static_cast<std::size_t>(params_.capacity), params_.seed);
  }
  window_.assign(static_cast<std::size_t>(li::kChannels) * li::kWindowSamples, 0.0f);
}

LearnedInertialEngine::~LearnedInertialEngine() = default;

std::optional<LearnedWindow> LearnedInertialEngine::Add(const ImuSample& sample, const Pose& X_WB,
                                                        const Eigen::Vector3d& b_g_I, const Eigen::Vector3d& b_a_I) {
  std::optional<LearnedWindow> out;
  if (filled_ == li::kWindowSamples) {
    const li::VelocityPrediction pred = network_->Step(window_.data(), head_);
    LearnedWindow w;
    w.t_a = t_a_;
    w.t_b = sample.t;
    w.X_WB_a = X_WB_a_;
    w.v_B = pred.v_B;
    w.variance_B = pred.log_var.array().exp().matrix();
    out = w;
    completed_.swap(window_);
    window_.resize(completed_.size());
    labelled_ = false;
    filled_ = 0;
  }
  if (filled_ == 0) {
    t_a_ = sample.t;
    X_WB_a_ = X_WB;
  }
  li::WriteWindowColumn(sample.w_I, sample.a_I, Eigen::Quaterniond(X_WB.linear()), b_g_I, b_a_I, R_BI_, filled_,
                        window_.data());
  ++filled_;
  return out;
}

std::optional<double> LearnedInertialEngine::Label(const Eigen::Vector3d& v_B) {
  if (!adapter_ || labelled_ || completed_.empty()) return std::nullopt;
  labelled_ = true;
  adapter_->Record(completed_.data(), head_, v_B);
  ++labelled_windows_;
  if (labelled_windows_ < params_.min_windows) return std::nullopt;
  ++steps_;
  return adapter_->Step(params_.batch);
}

}  // namespace gauntlet::estimator
