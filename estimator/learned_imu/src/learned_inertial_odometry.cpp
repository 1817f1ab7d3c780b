#include "gauntlet/estimator/learned_inertial_odometry.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "gauntlet/core/error.h"
#include "gauntlet/estimator/imu_preintegration.h"
#include "gauntlet/estimator/learned_imu/imu_sequence.h"
#include "gauntlet/estimator/learned_imu/inertial_network.h"

namespace gauntlet::estimator {

namespace li = learned_imu;

std::vector<ParamSpec> LearnedImuParamSpecs() {
  return {
      {"model", std::string("assets/models/learned_imu/shared.pt"), 0, 0,
       "weights of the inertial network (gauntlet train-imu); relative paths from the source root"},
      {"head", std::string(""), 0, 0, "network head to use; empty: the robot's platform"},
      {"static_init_s", 1.0, 0.0, 10.0, "s at the start averaged for the gyro bias (0: assume none)"},
  };
}

LearnedImuParams LearnedImuParamsFrom(const ParamMap& params) {
  ParamMap m;
  for (const ParamSpec& spec : LearnedImuParamSpecs()) m[spec.name] = spec.default_value;
  for (const auto& [k, v] : params) m[k] = v;
  LearnedImuParams p;
  p.model = std::get<std::string>(m.at("model"));
  p.head = std::get<std::string>(m.at("head"));
  p.static_init_s = std::get<double>(m.at("static_init_s"));
  return p;
}

LearnedInertialOdometry::LearnedInertialOdometry(std::string name, const LearnedImuParams& params,
                                                 const EstimatorContext& context)
    : name_(std::move(name)), params_(params), context_(context) {
  if (std::abs(context.imu_rate_hz - li::kSampleRateHz) > 1e-9) {
    std::ostringstream s;
    s << "estimator " << name_ << " (learned_imu): the network needs a " << li::kSampleRateHz
      << " Hz IMU (its windows are 1 s of 200 samples); the IMU runs at " << context.imu_rate_hz
      << " Hz (set sensors.imu.rate_hz: 200)";
    throw InputError(s.str());
  }
  std::filesystem::path model(params_.model);
  if (model.is_relative()) model = std::filesystem::path(GAUNTLET_SOURCE_ROOT) / model;
  network_ = std::make_unique<li::InertialNetwork>(li::InertialNetwork::Load(model));
  const std::string head = params_.head.empty() ? context_.platform : params_.head;
  head_ = network_->HeadIndex(head);
  li::SetComputeThreads(1);
  R_WB_ = context_.X_WB0.linear();
  p_a_ = context_.X_WB0.translation();
  R_a_ = R_WB_;
  v_W_ = context_.v_WB0_W;
  const double sa = context_.initial_attitude_sigma_rad, sp = context_.initial_position_sigma_m;
  P_theta_ = Eigen::Matrix3d::Identity() * sa * sa;
  P_p_ = Eigen::Matrix3d::Identity() * sp * sp;
  window_.assign(static_cast<std::size_t>(li::kChannels) * li::kWindowSamples, 0.0f);
  diagnostics_.columns = {"v_x", "v_y", "v_z", "sigma_x", "sigma_y", "sigma_z", "speed"};
}

LearnedInertialOdometry::~LearnedInertialOdometry() = default;

void LearnedInertialOdometry::CompleteWindow(const ImuSample& next) {
  const li::VelocityPrediction pred = network_->Step(window_.data(), head_);
  const double T = ToSeconds(next.t - t_a_);
  const Eigen::Vector3d d = R_a_ * pred.v_B * T;
  const Eigen::Vector3d var = pred.log_var.array().exp().matrix();
  p_a_ += d;
  P_p_ += R_a_ * var.asDiagonal() * R_a_.transpose() * T * T + Skew(d) * R_a_ * P_theta_ * R_a_.transpose() *
                                                                     Skew(d).transpose();
  v_W_ = R_a_ * pred.v_B;
  diagnostics_.Add(next.t, {pred.v_B.x(), pred.v_B.y(), pred.v_B.z(), std::sqrt(var.x()), std::sqrt(var.y()),
                            std::sqrt(var.z()), pred.v_B.norm()});
  t_a_ = next.t;
  R_a_ = R_WB_;
  filled_ = 0;
}

void LearnedInertialOdometry::AddImu(const ImuSample& sample) {
  const Eigen::Matrix3d R_BI = context_.X_BI.linear();
  if (!started_) {
    started_ = true;
    last_ = sample;
    t_a_ = sample.t;
  } else {
    const double dt = ToSeconds(sample.t - last_.t);
    if (dt <= 0.0) return;
    // Trapezoidal attitude with the mean bias-corrected rate, body frame.
    const Eigen::Vector3d w_B = R_BI * (0.5 * (last_.w_I + sample.w_I) - b_g_);
    R_WB_ = R_WB_ * ExpSO3(w_B * dt);
    const double ng = context_.gyro_noise_density;
    P_theta_ += Eigen::Matrix3d::Identity() * ng * ng * dt;
    last_ = sample;
  }
  if (!static_done_) {
    if (params_.static_init_s <= 0.0) {
      static_done_ = true;
    } else {
      static_window_.push_back(sample);
      if (ToSeconds(sample.t - static_window_.front().t) >= params_.static_init_s) {
        ImuNoise noise;
        noise.gyro_noise_density = context_.gyro_noise_density;
        noise.accel_noise_density = context_.accel_noise_density;
        noise.gyro_random_walk = context_.gyro_random_walk;
        noise.accel_random_walk = context_.accel_random_walk;
        const StaticInitResult r = StaticInitialisation(static_window_, StaticInitOptionsFor(noise, context_.imu_rate_hz));
        if (r.ok()) b_g_ = r.bias_gyro;
        static_done_ = true;
        static_window_.clear();
        static_window_.shrink_to_fit();
      }
    }
  }
  if (filled_ == li::kWindowSamples) CompleteWindow(sample);
  li::WriteWindowColumn(sample.w_I, sample.a_I, Eigen::Quaterniond(R_WB_), b_g_, Eigen::Vector3d::Zero(), R_BI,
                        filled_, window_.data());
  ++filled_;
}

StateEstimate LearnedInertialOdometry::Estimate() const {
  StateEstimate e;
  e.t = started_ ? last_.t : context_.t0;
  const double since = started_ ? ToSeconds(last_.t - t_a_) : 0.0;
  const Eigen::Vector3d p = p_a_ + v_W_ * since;
  e.X_WB = MakePose(R_WB_, p);
  e.v_WB_W = v_W_;
  e.b_g_I = b_g_;
  Matrix6d P = Matrix6d::Zero();
  // Body right perturbation [ρ, φ]: ρ = R_WBᵀ δp_W.
  P.block<3, 3>(0, 0) = R_WB_.transpose() * P_p_ * R_WB_;
  P.block<3, 3>(3, 3) = P_theta_;
  e.covariance = P;
  e.status = started_ ? EstimatorStatus::kOk : EstimatorStatus::kNotInitialized;
  return e;
}

}  // namespace gauntlet::estimator
