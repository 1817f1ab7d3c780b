#include "gauntlet/estimator/imu_dead_reckoning.h"

#include <cmath>

namespace gauntlet::estimator {

ImuDeadReckoning::ImuDeadReckoning(std::string name, const EstimatorContext& context)
    : name_(std::move(name)), context_(context) {
  const Pose X_WI = context_.X_WB0 * context_.X_BI;
  R_WI_ = X_WI.linear();
  p_WI_W_ = X_WI.translation();
  v_WI_W_ = context_.v_WB0_W;
  // The covariance starts from what the robot was told about its start.
  const auto sq = [](double x) { return x * x; };
  // The start errors are the body's (attitude φ_B, velocity, position);
  // the IMU's error states follow from X_WI = X_WB X_BI:
  //   δθ_I = R_IB φ_B,  δv_WI = δv_WB,  δp_WI = δp_WB − R_WB [p_BI]× φ_B.
  Eigen::Matrix<double, 9, 9> body = Eigen::Matrix<double, 9, 9>::Zero();
  body.block<3, 3>(0, 0).diagonal().setConstant(sq(context_.initial_attitude_sigma_rad));
  body.block<3, 3>(3, 3).diagonal().setConstant(sq(context_.initial_velocity_sigma_mps));
  body.block<3, 3>(6, 6).diagonal().setConstant(sq(context_.initial_position_sigma_m));
  Eigen::Matrix<double, 9, 9> J = Eigen::Matrix<double, 9, 9>::Identity();
  J.block<3, 3>(0, 0) = context_.X_BI.linear().transpose();
  J.block<3, 3>(6, 0) = -context_.X_WB0.linear() * Skew(context_.X_BI.translation());
  P_.setZero();
  P_.block<9, 9>(0, 0) = J * body * J.transpose();
  P_.block<3, 3>(9, 9).diagonal().setConstant(sq(context_.initial_gyro_bias_sigma));
  P_.block<3, 3>(12, 12).diagonal().setConstant(sq(context_.initial_accel_bias_sigma));
}

void ImuDeadReckoning::AddImu(const ImuSample& sample) {
  if (!started_) {
    // Lever arm: the IMU moves with v_I = v_B + R_WB (w_B × p_BI).
    const Eigen::Matrix3d R_WB = context_.X_WB0.linear();
    const Eigen::Vector3d w_B = context_.X_BI.linear() * sample.w_I;
    v_WI_W_ = context_.v_WB0_W + R_WB * w_B.cross(context_.X_BI.translation());
    last_ = sample;
    started_ = true;
    return;
  }
  const double dt = ToSeconds(sample.t - last_.t);
  if (dt <= 0.0) return;
  // Trapezoidal strapdown on SO(3): attitude with the mean rate, specific
  // force rotated at both ends.
  const Eigen::Vector3d w_mean = 0.5 * (last_.w_I + sample.w_I);
  const Eigen::Matrix3d R_prev = R_WI_;
  R_WI_ = R_prev * ExpSO3(w_mean * dt);
  const Eigen::Vector3d a_W = 0.5 * (R_prev * last_.a_I + R_WI_ * sample.a_I) + GravityW();
  p_WI_W_ += v_WI_W_ * dt + 0.5 * a_W * dt * dt;
  v_WI_W_ += a_W * dt;

  // Error-state covariance, first-order discretisation of
  // δθ' = -[ω]× δθ - δb_g - n_g, δv' = -R [a]× δθ - R δb_a - R n_a, δp' = δv.
  const Eigen::Vector3d a_mean = 0.5 * (last_.a_I + sample.a_I);
  Matrix15d F = Matrix15d::Identity();
  F.block<3, 3>(0, 0) = ExpSO3(-w_mean * dt);
  F.block<3, 3>(0, 9) = -Eigen::Matrix3d::Identity() * dt;
  F.block<3, 3>(3, 0) = -R_prev * Skew(a_mean) * dt;
  F.block<3, 3>(3, 12) = -R_prev * dt;
  F.block<3, 3>(6, 3) = Eigen::Matrix3d::Identity() * dt;
  // Gauss-Markov biases decay: δb' = -δb / τ + n_b.
  if (context_.gyro_bias_tau_s > 0.0) {
    F.block<3, 3>(9, 9) *= std::exp(-dt / context_.gyro_bias_tau_s);
  }
  if (context_.accel_bias_tau_s > 0.0) {
    F.block<3, 3>(12, 12) *= std::exp(-dt / context_.accel_bias_tau_s);
  }
  Matrix15d Q = Matrix15d::Zero();
  const double ng = context_.gyro_noise_density, na = context_.accel_noise_density;
  const double wg = context_.gyro_random_walk, wa = context_.accel_random_walk;
  Q.block<3, 3>(0, 0).diagonal().setConstant(ng * ng * dt);
  Q.block<3, 3>(3, 3).diagonal().setConstant(na * na * dt);
  Q.block<3, 3>(9, 9).diagonal().setConstant(wg * wg * dt);
  Q.block<3, 3>(12, 12).diagonal().setConstant(wa * wa * dt);
  P_ = F * P_ * F.transpose() + Q;
  last_ = sample;
}

StateEstimate ImuDeadReckoning::Estimate() const {
  StateEstimate e;
  e.t = started_ ? last_.t : context_.t0;
  const Pose X_WI = MakePose(R_WI_, p_WI_W_);
  const Pose X_IB = context_.X_BI.inverse();
  e.X_WB = X_WI * X_IB;
  // Body velocity from the IMU's: v_B = v_I + R_WI (w_I × p_IB).
  e.v_WB_W = v_WI_W_ + R_WI_ * last_.w_I.cross(X_IB.translation());
  // Map the IMU error (δp_W, δθ_I) to the body pose's right perturbation
  // [ρ_B; φ_B]: ρ = R_WBᵀ (δp − R_WI [p_IB]× δθ), φ = R_BI δθ.
  const Eigen::Matrix3d R_WB = e.X_WB.linear();
  Eigen::Matrix<double, 6, 6> J = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 6> P_pose;  // [δp_W, δθ_I]
  P_pose.block<3, 3>(0, 0) = P_.block<3, 3>(6, 6);
  P_pose.block<3, 3>(0, 3) = P_.block<3, 3>(6, 0);
  P_pose.block<3, 3>(3, 0) = P_.block<3, 3>(0, 6);
  P_pose.block<3, 3>(3, 3) = P_.block<3, 3>(0, 0);
  J.block<3, 3>(0, 0) = R_WB.transpose();
  J.block<3, 3>(0, 3) = -R_WB.transpose() * R_WI_ * Skew(X_IB.translation());
  J.block<3, 3>(3, 3) = context_.X_BI.linear();
  e.covariance = J * P_pose * J.transpose();
  e.status = started_ ? EstimatorStatus::kOk : EstimatorStatus::kNotInitialized;
  return e;
}

}  // namespace gauntlet::estimator
