#include "gauntlet/estimator/scan_registration.h"

#include <array>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>

#include <ceres/ceres.h>

#include "pose_manifold.h"

namespace gauntlet::estimator {
namespace {

using internal::kPoseAmbientSize;
using internal::MinusJacobianAt;
using internal::PlusJacobianAt;
using internal::PoseFromAmbient;
using internal::PoseToAmbient;
using AmbientMatrix = Eigen::Matrix<double, 6, 7, Eigen::RowMajor>;
using Row6 = Eigen::Matrix<double, 1, 6>;
using Matrix36 = Eigen::Matrix<double, 3, 6>;

// ------------------------------------------------ adaptive state direction
//
// The split asks for LiDAR information D H_L D (D = diag(√γ)) and prior
// information D' Λ D' (D' = diag(√(1 − γ))) along the body axes of the
// anchor X_a (the prior's pose, where γ was computed). The prior is a
// quadratic in δ = X ⊟ X_a, so its scaling is exact: ScaleInformation.
// LiDAR residuals are not quadratics, so their scaling is a reparametrisation
// of the pose they see. With δ_L = X_lidar ⊟ X_a, where X_lidar is the
// LiDAR-only optimum of the same association (solved first), every LiDAR
// residual of the fused solve is evaluated at
//
//   X_L(X) = X_a ⊞ η,   η = D δ + (I − D) δ_L,   δ = X ⊟ X_a.
//
// To second order the LiDAR cost is ½ (η − δ_L)ᵀ H_L (η − δ_L), so here it is
// ½ (δ − δ_L)ᵀ D H_L D (δ − δ_L): the LiDAR's own estimate with its
// information scaled by γ, exactly the split's meaning. Consequences:
// - The fused solution is the information-weighted mean
//   (D H_L D + D'ΛD')⁻¹ (D H_L D δ_L + D'ΛD' δ_prior): along an axis with
//   γ_i = 0 the LiDAR has no say (the prior's value), with γ_i = 1 all of
//   its own, and in between a blend that never goes beyond either source.
// - Where the LiDAR alone is degenerate (a corridor's axis), δ_L has no value
//   along the null direction; the LiDAR-only stage is damped towards the
//   anchor (lidar_only_damping), so δ_L takes the anchor's value there. γ
//   there is 0 (the direction earns no votes), so D removes it. Because the
//   null direction need not lie exactly along an anchor axis, δ_L along it
//   must stay bounded: an undamped solve drifts along it, and the drift would
//   leak into the other axes through (I − D) δ_L.
// - Without a prior and with every γ_i > 0 the solution is X_lidar.
// When D = I the map and the LiDAR-only stage are skipped altogether
// (X_L = X): that is the no-adaptation path, bit for bit.
//
// The tangent chain rule: with ε the right perturbation of X and ζ that of
// X_L, ζ = M ε with
//   M = blockdiag(Exp(η_rot)ᵀ, J_r(η_rot)) · D · blockdiag(Exp(δ_rot), J_r⁻¹(δ_rot)).

// The pose the LiDAR residuals see and the map from the body tangent of the
// parameter block to theirs, recomputed before every evaluation of the
// problem (shared by all residual blocks; Ceres writes the evaluation point
// into the parameter block first).
class LidarLinearization final : public ceres::EvaluationCallback {
 public:
  // LiDAR residuals see the parameter block x itself (D = I).
  void SetDirect(const double* x) {
    x_ = x;
    hook_ = false;
  }
  // LiDAR residuals see X_a ⊞ (D δ + (I − D) δ_L), D = diag(sqrt_lidar_scale).
  void SetScaled(const double* x, const Pose& X_a, const Vector6d& sqrt_lidar_scale,
                 const Vector6d& delta_lidar) {
    x_ = x;
    hook_ = true;
    X_a_ = X_a;
    D_ = sqrt_lidar_scale;
    delta_lidar_ = delta_lidar;
  }

  void PrepareForEvaluation(bool /*evaluate_jacobians*/, bool /*new_evaluation_point*/) override {
    Update();
  }

  void Update() {
    const Pose X = PoseFromAmbient(x_);
    if (!hook_) {
      R_L_ = X.linear();
      t_L_ = X.translation();
      M_.setIdentity();
      K_ = MinusJacobianAt(x_);
      return;
    }
    const Vector6d delta = PoseMinus(X, X_a_);
    const Vector6d eta =
        D_.cwiseProduct(delta) + (Vector6d::Ones() - D_).cwiseProduct(delta_lidar_);
    const Pose X_L = PosePlus(X_a_, eta);
    R_L_ = X_L.linear();
    t_L_ = X_L.translation();
    Matrix6d A = Matrix6d::Zero();  // ∂δ/∂ε
    A.block<3, 3>(0, 0) = ExpSO3(delta.tail<3>());
    A.block<3, 3>(3, 3) = RightJacobianSO3(delta.tail<3>()).inverse();
    Matrix6d B = Matrix6d::Zero();  // ∂ζ/∂η
    B.block<3, 3>(0, 0) = ExpSO3(eta.tail<3>()).transpose();
    B.block<3, 3>(3, 3) = RightJacobianSO3(eta.tail<3>());
    M_ = B * D_.asDiagonal() * A;
    K_ = M_ * MinusJacobianAt(x_);
  }

  const Eigen::Matrix3d& R_L() const { return R_L_; }
  const Eigen::Vector3d& t_L() const { return t_L_; }
  // M times the manifold's left inverse: turns a Jacobian in ζ into the
  // ambient Jacobian Ceres expects.
  const AmbientMatrix& K() const { return K_; }

 private:
  const double* x_ = nullptr;
  bool hook_ = false;
  Pose X_a_ = Pose::Identity();
  Vector6d D_ = Vector6d::Ones();
  Vector6d delta_lidar_ = Vector6d::Zero();
  Eigen::Matrix3d R_L_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t_L_ = Eigen::Vector3d::Zero();
  Matrix6d M_ = Matrix6d::Identity();
  AmbientMatrix K_ = AmbientMatrix::Zero();
};

// ∂(R s + t)/∂ζ for X_L ⊞ ζ: [R, −R [s]×].
Matrix36 PointJacobian(const Eigen::Matrix3d& R, const Eigen::Vector3d& s_B) {
  Matrix36 J;
  J.leftCols<3>() = R;
  J.rightCols<3>() = -R * Skew(s_B);
  return J;
}

// Writes J_ζ · K row-major into a Ceres ambient Jacobian.
template <int kRows>
void WriteAmbient(const Eigen::Matrix<double, kRows, 6>& J_zeta, const AmbientMatrix& K,
                  double* out) {
  Eigen::Map<Eigen::Matrix<double, kRows, 7, Eigen::RowMajor>> J(out);
  J = J_zeta * K;
}

// r = c nᵀ (R_L s + t_L − q), c = √w / σ.
class PlaneCost final : public ceres::SizedCostFunction<1, 7> {
 public:
  PlaneCost(const LidarLinearization* lin, const Eigen::Vector3d& s_B, const PlaneResidual& c,
            double scale)
      : lin_(lin), s_B_(s_B), q_W_(c.q_W), n_W_(c.n_W.normalized()), scale_(scale) {}

  bool Evaluate(double const* const* /*parameters*/, double* residuals,
                double** jacobians) const override {
    const Eigen::Matrix3d& R = lin_->R_L();
    residuals[0] = scale_ * n_W_.dot(R * s_B_ + lin_->t_L() - q_W_);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      // ∂r/∂ζ = c [nᵀ R, (s × Rᵀ n)ᵀ].
      Row6 J;
      J.head<3>() = scale_ * (R.transpose() * n_W_).transpose();
      J.tail<3>() = scale_ * s_B_.cross(R.transpose() * n_W_).transpose();
      WriteAmbient<1>(J, lin_->K(), jacobians[0]);
    }
    return true;
  }

 private:
  const LidarLinearization* lin_;
  Eigen::Vector3d s_B_, q_W_, n_W_;
  double scale_;
};

// r = P (R_L s + t_L − q) with a fixed 3×3 P: c (I − d dᵀ) for a point on
// a line of direction d (its distance to the line), c I for a point.
class ProjectedPointCost final : public ceres::SizedCostFunction<3, 7> {
 public:
  ProjectedPointCost(const LidarLinearization* lin, const Eigen::Vector3d& s_B, const Eigen::Vector3d& q_W,
                     const Eigen::Matrix3d& P)
      : lin_(lin), s_B_(s_B), q_W_(q_W), P_(P) {}

  bool Evaluate(double const* const* /*parameters*/, double* residuals,
                double** jacobians) const override {
    const Eigen::Matrix3d& R = lin_->R_L();
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = P_ * (R * s_B_ + lin_->t_L() - q_W_);
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      const Matrix36 J = P_ * PointJacobian(R, s_B_);
      WriteAmbient<3>(J, lin_->K(), jacobians[0]);
    }
    return true;
  }

 private:
  const LidarLinearization* lin_;
  Eigen::Vector3d s_B_, q_W_;
  Eigen::Matrix3d P_;
};

// r = L (X ⊟ X_prior), Lᵀ L the (scaled) prior information. Sees the
// parameter block itself, never the LiDAR's reparametrised pose.
class PriorCost final : public ceres::SizedCostFunction<6, 7> {
 public:
  PriorCost(const Pose& X_prior, const Matrix6d& sqrt_information)
      : X_prior_(X_prior), L_(sqrt_information) {}

  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override {
    const Pose X = PoseFromAmbient(parameters[0]);
    const Vector6d delta = PoseMinus(X, X_prior_);
    Eigen::Map<Vector6d> r(residuals);
    r = L_ * delta;
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      // ∂δ/∂ε = blockdiag(R_priorᵀ R, J_r⁻¹(δ_rot)).
      Matrix6d A = Matrix6d::Zero();
      A.block<3, 3>(0, 0) = X_prior_.linear().transpose() * X.linear();
      A.block<3, 3>(3, 3) = RightJacobianSO3(delta.tail<3>()).inverse();
      const Matrix6d J = L_ * A;
      WriteAmbient<6>(J, MinusJacobianAt(parameters[0]), jacobians[0]);
    }
    return true;
  }

 private:
  Pose X_prior_;
  Matrix6d L_;
};

// The symmetric square root of a positive semi-definite matrix (negative
// round-off eigenvalues clipped to 0).
Matrix6d SymmetricSqrt(const Matrix6d& A) {
  const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(0.5 * (A + A.transpose()));
  const Vector6d s = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return eig.eigenvectors() * s.asDiagonal() * eig.eigenvectors().transpose();
}

// The loss in whitened units (residuals divided by σ).
std::unique_ptr<ceres::LossFunction> MakeLoss(const ScanRegistrationParams& params) {
  const double a = params.loss_scale_m / params.lidar_sigma_m;
  switch (params.loss) {
    case RobustLoss::kNone: return nullptr;
    case RobustLoss::kHuber: return std::make_unique<ceres::HuberLoss>(a);
    case RobustLoss::kCauchy: return std::make_unique<ceres::CauchyLoss>(a);
    case RobustLoss::kTukey: return std::make_unique<ceres::TukeyLoss>(a);
  }
  return nullptr;
}

// One association's residual blocks, owned here (the Problem borrows them).
struct LidarBlocks {
  std::vector<std::unique_ptr<ceres::CostFunction>> costs;
  int num_plane = 0;
  int num_line = 0;
  int num_point = 0;
};

LidarBlocks MakeLidarBlocks(const Correspondences& corr, const Pose& X_BS,
                            const LidarLinearization* lin, double sigma_m) {
  LidarBlocks out;
  const auto scale = [sigma_m](double w) { return std::sqrt(w) / sigma_m; };
  for (const PlaneResidual& c : corr.planes) {
    if (!(c.weight > 0.0)) continue;
    out.costs.push_back(std::make_unique<PlaneCost>(lin, X_BS * c.p_SP_S, c, scale(c.weight)));
    ++out.num_plane;
  }
  for (const LineResidual& c : corr.lines) {
    if (!(c.weight > 0.0)) continue;
    const Eigen::Vector3d d = c.d_W.normalized();
    out.costs.push_back(std::make_unique<ProjectedPointCost>(
        lin, X_BS * c.p_SP_S, c.q_W, scale(c.weight) * (Eigen::Matrix3d::Identity() - d * d.transpose())));
    ++out.num_line;
  }
  for (const PointResidual& c : corr.points) {
    if (!(c.weight > 0.0)) continue;
    out.costs.push_back(std::make_unique<ProjectedPointCost>(lin, X_BS * c.p_SP_S, c.q_W,
                                                             scale(c.weight) * Eigen::Matrix3d::Identity()));
    ++out.num_point;
  }
  return out;
}

// Adds J_εᵀ ρ'(s) J_ε of one block to H, J_ε = J_ambient · PlusJacobian.
void AccumulateInformation(const ceres::CostFunction& cost, const ceres::LossFunction* loss,
                           const double* x, const internal::PlusJacobianMatrix& P, Matrix6d* H) {
  // At most 6 rows (the prior): fixed-capacity storage, no allocation.
  const int m = cost.num_residuals();
  Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1> r(m);
  Eigen::Matrix<double, Eigen::Dynamic, 7, Eigen::RowMajor, 6, 7> J_amb(m, 7);
  const double* params[] = {x};
  double* jac[] = {J_amb.data()};
  if (!cost.Evaluate(params, r.data(), jac)) return;
  double weight = 1.0;
  if (loss != nullptr) {
    double rho[3];
    loss->Evaluate(r.squaredNorm(), rho);
    weight = rho[1];
  }
  const Eigen::Matrix<double, Eigen::Dynamic, 6, 0, 6, 6> J = J_amb * P;
  *H += weight * J.transpose() * J;
}

bool AllOnes(const Vector6d& v) { return (v.array() == 1.0).all(); }

}  // namespace

std::string_view ToString(RobustLoss loss) {
  switch (loss) {
    case RobustLoss::kNone: return "none";
    case RobustLoss::kHuber: return "huber";
    case RobustLoss::kCauchy: return "cauchy";
    case RobustLoss::kTukey: return "tukey";
  }
  return "unknown";
}

std::string_view ToString(RegistrationStatus status) {
  switch (status) {
    case RegistrationStatus::kOk: return "ok";
    case RegistrationStatus::kDegenerate: return "degenerate";
    case RegistrationStatus::kNoResiduals: return "no_residuals";
    case RegistrationStatus::kSolverFailed: return "solver_failed";
  }
  return "unknown";
}

void ScanRegistrationParams::Validate(const SourceLocation& where, std::string_view path) const {
  CheckField(std::isfinite(lidar_sigma_m) && lidar_sigma_m > 0.0, where, path, "lidar_sigma_m",
        lidar_sigma_m, "must be a finite length > 0 m");
  CheckField(std::isfinite(loss_scale_m) && loss_scale_m > 0.0, where, path, "loss_scale_m",
        loss_scale_m, "must be a finite length > 0 m");
  CheckField(max_outer_iterations >= 1, where, path, "max_outer_iterations", max_outer_iterations,
        "must be >= 1");
  CheckField(max_solver_iterations >= 1, where, path, "max_solver_iterations", max_solver_iterations,
        "must be >= 1");
  CheckField(outer_step_tolerance >= 0.0, where, path, "outer_step_tolerance", outer_step_tolerance,
        "must be >= 0");
  CheckField(function_tolerance >= 0.0, where, path, "function_tolerance", function_tolerance,
        "must be >= 0");
  CheckField(gradient_tolerance >= 0.0, where, path, "gradient_tolerance", gradient_tolerance,
        "must be >= 0");
  CheckField(parameter_tolerance >= 0.0, where, path, "parameter_tolerance", parameter_tolerance,
        "must be >= 0");
  CheckField(lidar_only_damping >= 0.0 && lidar_only_damping < 1.0, where, path, "lidar_only_damping",
        lidar_only_damping, "must be in [0, 1)");
  CheckField(degenerate_eigenvalue_ratio >= 0.0, where, path, "degenerate_eigenvalue_ratio",
        degenerate_eigenvalue_ratio, "must be >= 0");
}

ScanRegistrationResult RegisterScan(const ScanRegistrationInput& input,
                                    const AssociateFn& associate,
                                    const ScanRegistrationParams& params) {
  params.Validate();
  const auto start = std::chrono::steady_clock::now();
  ScanRegistrationResult result;
  result.X_WB = input.X_WB_init;

  // The adaptive state direction: the LiDAR map is engaged only when some
  // axis is scaled; the prior is scaled only when its split is not 1.
  const Pose X_anchor = input.prior ? input.prior->X_WB : input.X_WB_init;
  const bool hook = input.split && !AllOnes(input.split->lidar);
  const Vector6d sqrt_lidar =
      hook ? Vector6d(input.split->lidar.cwiseMax(0.0).cwiseMin(1.0).cwiseSqrt())
           : Vector6d::Ones();
  std::unique_ptr<PriorCost> prior_cost;
  if (input.prior) {
    Matrix6d information = input.prior->information;
    if (input.split && !AllOnes(input.split->prior)) {
      information = ScaleInformation(information, input.split->prior);
    }
    if (!information.isZero(0.0)) {
      prior_cost = std::make_unique<PriorCost>(input.prior->X_WB, SymmetricSqrt(information));
    }
  }

  const std::unique_ptr<ceres::LossFunction> loss = MakeLoss(params);
  internal::PoseManifold manifold;
  std::array<double, kPoseAmbientSize> x{};
  PoseToAmbient(input.X_WB_init, x.data());

  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_NORMAL_CHOLESKY;
  options.max_num_iterations = params.max_solver_iterations;
  options.function_tolerance = params.function_tolerance;
  options.gradient_tolerance = params.gradient_tolerance;
  options.parameter_tolerance = params.parameter_tolerance;
  options.num_threads = 1;
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;

  // One Ceres solve of the current blocks (and the prior, when given) for
  // the pose in `x_solve`, warm-started there.
  LidarLinearization lin;
  LidarBlocks blocks;
  bool failed = false;
  const auto solve = [&](double* x_solve, PriorCost* prior) {
    ceres::Problem::Options problem_options;
    problem_options.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
    problem_options.evaluation_callback = &lin;
    // Every block is built here with matching sizes and one parameter block.
    problem_options.disable_all_safety_checks = true;
    ceres::Problem problem(problem_options);
    problem.AddParameterBlock(x_solve, kPoseAmbientSize, &manifold);
    for (const auto& cost : blocks.costs) {
      problem.AddResidualBlock(cost.get(), loss.get(), x_solve);
    }
    if (prior != nullptr) problem.AddResidualBlock(prior, nullptr, x_solve);
    ceres::Solver::Summary summary;
    ceres::Solve(options, &problem, &summary);
    // summary.iterations holds iteration 0 (the initial evaluation) too.
    result.solver_iterations += static_cast<int>(summary.iterations.size()) - 1;
    if (!summary.IsSolutionUsable() || !std::isfinite(summary.final_cost)) failed = true;
    return summary;
  };

  for (int k = 0; k < params.max_outer_iterations && !failed; ++k) {
    const Pose X_k = PoseFromAmbient(x.data());
    const Correspondences corr = associate(X_k);
    ++result.outer_iterations;
    blocks = MakeLidarBlocks(corr, input.X_BS, &lin, params.lidar_sigma_m);
    if (blocks.costs.empty() && !prior_cost) break;

    if (hook && !blocks.costs.empty()) {
      // The LiDAR-only optimum δ_L of this association, from X_k.
      // A direction the LiDAR leaves free has no optimum of its own: a
      // damping of lidar_only_damping times the mean LiDAR information,
      // towards the anchor, holds it at the anchor's value and moves the
      // rest by a relative 1e-8 at the default.
      std::array<double, kPoseAmbientSize> x_lidar = x;
      lin.SetDirect(x_lidar.data());
      lin.Update();
      const internal::PlusJacobianMatrix P_k = PlusJacobianAt(x_lidar.data());
      Matrix6d H_k = Matrix6d::Zero();
      for (const auto& cost : blocks.costs) {
        AccumulateInformation(*cost, loss.get(), x_lidar.data(), P_k, &H_k);
      }
      const double damping = params.lidar_only_damping * H_k.trace() / 6.0;
      PriorCost regulariser(X_anchor, std::sqrt(damping) * Matrix6d::Identity());
      solve(x_lidar.data(), damping > 0.0 ? &regulariser : nullptr);
      if (failed) break;
      lin.SetScaled(x.data(), X_anchor, sqrt_lidar,
                    PoseMinus(PoseFromAmbient(x_lidar.data()), X_anchor));
    } else {
      lin.SetDirect(x.data());
    }
    const ceres::Solver::Summary summary = solve(x.data(), prior_cost.get());
    if (k == 0) result.initial_cost = summary.initial_cost;
    result.final_cost = summary.final_cost;
    if (PoseMinus(PoseFromAmbient(x.data()), X_k).norm() < params.outer_step_tolerance) break;
  }
  result.X_WB = PoseFromAmbient(x.data());
  result.num_plane = blocks.num_plane;
  result.num_line = blocks.num_line;
  result.num_point = blocks.num_point;

  if (blocks.costs.empty() && !prior_cost) {
    result.status = RegistrationStatus::kNoResiduals;
    result.X_WB = input.X_WB_init;
  } else if (failed) {
    result.status = RegistrationStatus::kSolverFailed;
  } else {
    // H = Σ ρ'(s) J_εᵀ J_ε + prior, J_ε the Jacobian in the body tangent of
    // the solution (Gauss-Newton; the loss's curvature term is left out so
    // H stays positive semi-definite).
    lin.Update();
    const internal::PlusJacobianMatrix P = PlusJacobianAt(x.data());
    Matrix6d H = Matrix6d::Zero();
    for (const auto& cost : blocks.costs) {
      AccumulateInformation(*cost, loss.get(), x.data(), P, &H);
    }
    if (prior_cost) AccumulateInformation(*prior_cost, nullptr, x.data(), P, &H);
    H = 0.5 * (H + H.transpose());
    result.information = H;
    const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(H);
    result.information_eigenvalues = eig.eigenvalues();
    const double lambda_max = eig.eigenvalues()(5);
    const double lambda_min = eig.eigenvalues()(0);
    if (!(lambda_max > 0.0) || lambda_min <= params.degenerate_eigenvalue_ratio * lambda_max) {
      result.status = RegistrationStatus::kDegenerate;
      result.covariance.setConstant(std::numeric_limits<double>::infinity());
    } else {
      result.status = RegistrationStatus::kOk;
      result.covariance = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                          eig.eigenvectors().transpose();
    }
  }
  result.solve_time_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace gauntlet::estimator
