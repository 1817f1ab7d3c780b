#include "gauntlet/estimator/inertial_filter.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "gauntlet/core/axes.h"
#include "gauntlet/estimator/scan_registration.h"

namespace gauntlet::estimator {
namespace {

// Floors of the start uncertainty, so the first inertial prior has finite
// information even when the start state is handed over exactly: 1 mm,
// 0.1 mrad, 1 mm/s, well below what one update registers.
constexpr double kMinPositionSigma_m = 1e-3;
constexpr double kMinAttitudeSigma_rad = 1e-4;
constexpr double kMinVelocitySigma_mps = 1e-3;
constexpr double kMinGyroBiasSigma = 1e-5;   // rad/s
constexpr double kMinAccelBiasSigma = 1e-4;  // m/s²

double Sq(double x) { return x * x; }

Matrix6d Symmetric(const Matrix6d& m) { return 0.5 * (m + m.transpose()); }

}  // namespace

InertialFilter::InertialFilter(const EstimatorContext& context, double static_init_s)
    : context_(context), static_init_s_(static_init_s) {
  noise_ = {context_.gyro_noise_density, context_.accel_noise_density, context_.gyro_random_walk,
            context_.accel_random_walk};
  noise_.Validate();
}

Pose InertialFilter::BodyPose(const NavState& state) const {
  return MakePose(state.R_WI, state.p_WI_W) * context_.X_BI.inverse();
}

Eigen::Matrix<double, 6, 15> InertialFilter::PoseJacobian(const NavState& state) const {
  // X_WB = X_WI X_IB: ρ_B = R_WBᵀ (δp − R_WI [p_IB]× δφ), φ_B = R_BI δφ.
  const Pose X_IB = context_.X_BI.inverse();
  const Eigen::Matrix3d R_WB = state.R_WI * X_IB.linear();
  Eigen::Matrix<double, 6, 15> J = Eigen::Matrix<double, 6, 15>::Zero();
  J.block<3, 3>(0, 6) = R_WB.transpose();
  J.block<3, 3>(0, 0) = -R_WB.transpose() * state.R_WI * Skew(X_IB.translation());
  J.block<3, 3>(3, 0) = context_.X_BI.linear();
  return J;
}

void InertialFilter::Reset(const NavState& state, const Matrix15d& P) {
  state_k_ = state;
  current_ = state;
  P_k_ = 0.5 * (P + P.transpose());
  preintegration_.emplace(bias_gyro_, bias_accel_, noise_);
  ++resets_;
}

void InertialFilter::Start(const ImuSample& sample) {
  started_ = true;
  last_ = sample;
  NavState start;
  const Pose X_WI = context_.X_WB0 * context_.X_BI;
  start.R_WI = X_WI.linear();
  start.p_WI_W = X_WI.translation();
  // Lever arm: the IMU moves with v_I = v_B + R_WB (w_B × p_BI).
  const Eigen::Vector3d w_B = context_.X_BI.linear() * sample.w_I;
  start.v_WI_W = context_.v_WB0_W + context_.X_WB0.linear() * w_B.cross(context_.X_BI.translation());
  // The body's start errors mapped to the IMU's error state (as in
  // imu_dead_reckoning.cpp), with the floors above.
  Eigen::Matrix<double, 9, 9> body = Eigen::Matrix<double, 9, 9>::Zero();
  body.block<3, 3>(0, 0).diagonal().setConstant(
      Sq(std::max(context_.initial_attitude_sigma_rad, kMinAttitudeSigma_rad)));
  body.block<3, 3>(3, 3).diagonal().setConstant(
      Sq(std::max(context_.initial_velocity_sigma_mps, kMinVelocitySigma_mps)));
  body.block<3, 3>(6, 6).diagonal().setConstant(
      Sq(std::max(context_.initial_position_sigma_m, kMinPositionSigma_m)));
  Eigen::Matrix<double, 9, 9> J = Eigen::Matrix<double, 9, 9>::Identity();
  J.block<3, 3>(0, 0) = context_.X_BI.linear().transpose();
  J.block<3, 3>(6, 0) = -context_.X_WB0.linear() * Skew(context_.X_BI.translation());
  Matrix15d P = Matrix15d::Zero();
  P.block<9, 9>(0, 0) = J * body * J.transpose();
  P.block<3, 3>(9, 9).diagonal().setConstant(Sq(std::max(context_.initial_gyro_bias_sigma, kMinGyroBiasSigma)));
  P.block<3, 3>(12, 12).diagonal().setConstant(
      Sq(std::max(context_.initial_accel_bias_sigma, kMinAccelBiasSigma)));
  Reset(start, P);
  // Static initialisation only for a robot told it starts at rest.
  initialised_ = !(static_init_s_ > 0.0 && context_.v_WB0_W.norm() < 1e-6);
  if (!initialised_) static_window_.push_back(sample);
}

bool InertialFilter::AddImu(const ImuSample& sample) {
  if (!started_) {
    Start(sample);
    return true;
  }
  if (sample.t <= last_.t) return false;
  preintegration_->Integrate(last_, sample);
  last_ = sample;
  current_ = preintegration_->Predict(state_k_);
  if (!initialised_) {
    static_window_.push_back(sample);
    if (ToSeconds(sample.t - static_window_.front().t) >= static_init_s_) FinishStaticInit();
  }
  return true;
}

void InertialFilter::FinishStaticInit() {
  initialised_ = true;
  std::vector<ImuSample> window;
  window.swap(static_window_);
  StaticInitOptions options = StaticInitOptionsFor(noise_, context_.imu_rate_hz);
  options.min_samples = std::max(2, static_cast<int>(window.size()) - 1);
  const StaticInitResult r = StaticInitialisation(window, options);
  if (!r.ok()) return;  // moving: keep the zero biases and the propagation
  // At rest the gyro reads its bias; with the attitude known from the
  // surveyed start, the accelerometer's mean minus gravity in I is its bias
  // on all three axes.
  Eigen::Vector3d a_mean = Eigen::Vector3d::Zero();
  for (const ImuSample& s : window) a_mean += s.a_I;
  a_mean /= static_cast<double>(window.size());
  const NavState& start = state_k_;
  const Eigen::Vector3d bias_gyro = r.bias_gyro;
  const Eigen::Vector3d bias_accel = a_mean + start.R_WI.transpose() * GravityW();
  // A smooth start (a ramp of constant acceleration, a steady turn) passes
  // the variance tests of a static window but reads as a bias far beyond
  // what the IMU is said to have: beyond 5σ of the prior spread and of the
  // white noise of an N-sample mean, the window is motion, not bias.
  const double n = static_cast<double>(window.size());
  const double rate = context_.imu_rate_hz;
  const double gyro_limit = 5.0 * std::hypot(std::max(context_.initial_gyro_bias_sigma, kMinGyroBiasSigma),
                                             noise_.gyro_noise_density * std::sqrt(rate / n));
  const double accel_limit = 5.0 * std::hypot(std::max(context_.initial_accel_bias_sigma, kMinAccelBiasSigma),
                                              noise_.accel_noise_density * std::sqrt(rate / n));
  if (bias_gyro.cwiseAbs().maxCoeff() > gyro_limit || bias_accel.cwiseAbs().maxCoeff() > accel_limit) return;
  bias_gyro_ = bias_gyro;
  bias_accel_ = bias_accel;
  // The restarted state: the start pose at rest now, biases known to the
  // white noise of their means (σ √rate / √N).
  NavState rest = start;
  rest.v_WI_W.setZero();
  Matrix15d P = P_k_;
  P.block<3, 15>(9, 0).setZero();
  P.block<15, 3>(0, 9).setZero();
  P.block<3, 15>(12, 0).setZero();
  P.block<15, 3>(0, 12).setZero();
  P.block<3, 3>(9, 9).diagonal().setConstant(
      std::max(Sq(noise_.gyro_noise_density) * rate / n, Sq(kMinGyroBiasSigma)));
  P.block<3, 3>(12, 12).diagonal().setConstant(
      std::max(Sq(noise_.accel_noise_density) * rate / n, Sq(kMinAccelBiasSigma)));
  Reset(rest, P);
}

Matrix15d InertialFilter::PredictedCovariance() const {
  Matrix15d P = preintegration_->PropagateCovariance(state_k_, P_k_, bias_gyro_, bias_accel_);
  if (inflated_) P += inflation_;
  return P;
}

void InertialFilter::SetPoseInflation(double sigma_position_m, double sigma_rotation_rad) {
  inflation_.setZero();
  // Error states [δφ, δv, δp, δb_g, δb_a]: isotropic blocks, so the frame
  // of each (IMU for δφ, world for δp) does not matter.
  inflation_.block<3, 3>(0, 0).diagonal().setConstant(sigma_rotation_rad * sigma_rotation_rad);
  inflation_.block<3, 3>(6, 6).diagonal().setConstant(sigma_position_m * sigma_position_m);
  inflated_ = sigma_position_m > 0.0 || sigma_rotation_rad > 0.0;
}

InertialPosePrior InertialFilter::PosePrior() const {
  const Matrix15d P_pred = PredictedCovariance();
  const Eigen::Matrix<double, 6, 15> J = PoseJacobian(current_);
  InertialPosePrior prior;
  prior.X_WB = BodyPose(current_);
  prior.covariance = Symmetric(J * P_pred * J.transpose());
  prior.information = Symmetric(Eigen::LDLT<Matrix6d>(prior.covariance).solve(Matrix6d::Identity()));
  return prior;
}

void InertialFilter::ConditionOnPose(const Pose& X_WB, const Matrix6d& covariance) {
  const Matrix15d P_pred = PredictedCovariance();
  const Eigen::Matrix<double, 6, 15> J = PoseJacobian(current_);
  const Matrix6d S = Symmetric(J * P_pred * J.transpose());
  const Eigen::LDLT<Matrix6d> S_ldlt(S);
  const Vector6d delta = PoseMinus(X_WB, BodyPose(current_));
  const Eigen::Matrix<double, 15, 6> K = P_pred * J.transpose() * S_ldlt.solve(Matrix6d::Identity());
  const Eigen::Matrix<double, 15, 1> dx = K * delta;
  NavState post;
  const Pose X_WI = X_WB * context_.X_BI;
  post.R_WI = X_WI.linear();
  post.p_WI_W = X_WI.translation();
  post.v_WI_W = current_.v_WI_W + dx.segment<3>(3);
  bias_gyro_ += dx.segment<3>(9);
  bias_accel_ += dx.segment<3>(12);
  const Matrix15d P_post = P_pred - K * S * K.transpose() + K * covariance * K.transpose();
  Reset(post, P_post);
}

void InertialFilter::ConditionOnVelocity(const Eigen::Vector3d& v_WI_W, const Eigen::Matrix3d& information) {
  // The directions Λ measures, each with its variance 1/λ.
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(0.5 * (information + information.transpose()));
  const double floor = 1e-12 * std::max(1.0, eig.eigenvalues().cwiseAbs().maxCoeff());
  std::vector<int> rows;
  for (int k = 0; k < 3; ++k) {
    if (eig.eigenvalues()(k) > floor) rows.push_back(k);
  }
  if (rows.empty()) return;
  const int m = static_cast<int>(rows.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(m, 15);
  Eigen::VectorXd innovation(m);
  Eigen::MatrixXd R = Eigen::MatrixXd::Zero(m, m);
  for (int r = 0; r < m; ++r) {
    const Eigen::Vector3d u = eig.eigenvectors().col(rows[static_cast<std::size_t>(r)]);
    H.block<1, 3>(r, 3) = u.transpose();
    innovation(r) = u.dot(v_WI_W - current_.v_WI_W);
    R(r, r) = 1.0 / eig.eigenvalues()(rows[static_cast<std::size_t>(r)]);
  }
  const Matrix15d P_pred = PredictedCovariance();
  const Eigen::MatrixXd S = H * P_pred * H.transpose() + R;
  const Eigen::MatrixXd K = P_pred * H.transpose() * Eigen::LDLT<Eigen::MatrixXd>(S).solve(Eigen::MatrixXd::Identity(m, m));
  const Eigen::Matrix<double, 15, 1> dx = K * innovation;
  NavState post = current_;
  post.R_WI = current_.R_WI * ExpSO3(dx.segment<3>(0));
  post.v_WI_W += dx.segment<3>(3);
  post.p_WI_W += dx.segment<3>(6);
  bias_gyro_ += dx.segment<3>(9);
  bias_accel_ += dx.segment<3>(12);
  // Joseph form: stays positive semi-definite whatever the gain's rounding.
  const Matrix15d I_KH = Matrix15d::Identity() - K * H;
  const Matrix15d P_post = I_KH * P_pred * I_KH.transpose() + K * R * K.transpose();
  Reset(post, P_post);
}

StateEstimate InertialFilter::Estimate(EstimatorStatus status) const {
  StateEstimate e;
  e.t = started_ ? last_.t : context_.t0;
  if (!started_) {
    e.X_WB = context_.X_WB0;
    e.v_WB_W = context_.v_WB0_W;
    return e;
  }
  e.X_WB = BodyPose(current_);
  const Pose X_IB = context_.X_BI.inverse();
  e.v_WB_W = current_.v_WI_W + current_.R_WI * (last_.w_I - bias_gyro_).cross(X_IB.translation());
  const Matrix15d P = PredictedCovariance();
  const Eigen::Matrix<double, 6, 15> J = PoseJacobian(current_);
  e.covariance = J * P * J.transpose();
  e.b_g_I = bias_gyro_;
  e.b_a_I = bias_accel_;
  e.status = status;
  return e;
}

FusedPose FusePoses(const Pose& a, const Matrix6d& information_a, const Pose& b, const Matrix6d& information_b) {
  const Matrix6d H = Symmetric(information_a + information_b);
  const Eigen::LDLT<Matrix6d> ldlt(H);
  FusedPose out;
  out.X_WB = PosePlus(a, ldlt.solve(information_b * PoseMinus(b, a)));
  out.covariance = Symmetric(ldlt.solve(Matrix6d::Identity()));
  return out;
}

}  // namespace gauntlet::estimator
