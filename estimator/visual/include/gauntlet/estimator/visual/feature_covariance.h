// The uncertainty of a tracked image feature (Super Odometry's visual
// adaptive feature selection, DESIGN §4): a KLT track minimises the
// photometric error over a window, whose Gauss-Newton Hessian is the
// structure tensor G = Σ_w ∇I ∇Iᵀ. With image noise σ_I the tracked
// position has covariance σ_I² G⁻¹. Written in the paper's form, the
// eigen-decomposition G = R_θ diag(λ1, λ2) R_θᵀ gives
//
//   Σ_2D,θ = R_θ Σ_SE(2) R_θᵀ,   Σ_SE(2) = diag(σ_I²/λ1, σ_I²/λ2),
//
// an ellipse whose long axis lies along an edge (the aperture problem: a
// feature on a straight edge slides along it). Images are 8-bit grey,
// row-major; gradients are central differences in grey levels per pixel.
#pragma once

#include <cstdint>

#include <Eigen/Core>

namespace gauntlet::estimator::visual {

// An 8-bit grey image borrowed from its owner (row-major, `stride` bytes per row).
struct GreyView {
  const std::uint8_t* data = nullptr;
  int width = 0;
  int height = 0;
  int stride = 0;
  std::uint8_t at(int x, int y) const { return data[static_cast<std::ptrdiff_t>(y) * stride + x]; }
};

// A feature's structure tensor and the covariance it implies.
struct FeatureCovariance {
  Eigen::Matrix2d G = Eigen::Matrix2d::Zero();           // Σ_w ∇I ∇Iᵀ, grey levels²
  double lambda_min = 0.0;                               // eigenvalues of G, grey levels²
  double lambda_max = 0.0;
  double theta_rad = 0.0;                                // direction of the strong gradient (λ_max)
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();  // px², R_θ Σ_SE(2) R_θᵀ (+ the floor)
  // λ_max / λ_min: 1 for a corner, large for an edge, +inf for a flat patch.
  double anisotropy() const;
  bool ok() const { return lambda_min > 0.0; }
};

// The covariance of a feature at pixel (u, v) tracked over a square window
// of half-size `half_window` px: bilinear samples at sub-pixel positions,
// central-difference gradients. `intensity_sigma` is σ_I in grey levels,
// `min_sigma_px` a floor added as min_sigma_px² I (KLT's own resolution).
// A window that leaves the image (with a one-pixel border) or a flat patch
// gives ok() = false and an infinite covariance.
FeatureCovariance ComputeFeatureCovariance(const GreyView& image, double u, double v, int half_window,
                                           double intensity_sigma, double min_sigma_px);

}  // namespace gauntlet::estimator::visual
