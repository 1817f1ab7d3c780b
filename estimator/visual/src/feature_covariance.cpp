#include "gauntlet/estimator/visual/feature_covariance.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace gauntlet::estimator::visual {

double FeatureCovariance::anisotropy() const {
  return lambda_min > 0.0 ? lambda_max / lambda_min : std::numeric_limits<double>::infinity();
}

FeatureCovariance ComputeFeatureCovariance(const GreyView& image, double u, double v, int half_window,
                                           double intensity_sigma, double min_sigma_px) {
  FeatureCovariance out;
  const double inf = std::numeric_limits<double>::infinity();
  out.covariance = Eigen::Matrix2d::Identity() * inf;
  // Window samples at (u + i, v + j); each needs its neighbours at ±1 px
  // and the bilinear cell to the right and below.
  const int cu = static_cast<int>(std::floor(u)), cv = static_cast<int>(std::floor(v));
  if (cu - half_window - 1 < 0 || cv - half_window - 1 < 0 || cu + half_window + 2 >= image.width ||
      cv + half_window + 2 >= image.height) {
    return out;
  }
  const double fu = u - cu, fv = v - cv;
  const double w00 = (1 - fu) * (1 - fv), w10 = fu * (1 - fv), w01 = (1 - fu) * fv, w11 = fu * fv;
  const auto sample = [&](int x, int y) {
    return w00 * image.at(x, y) + w10 * image.at(x + 1, y) + w01 * image.at(x, y + 1) + w11 * image.at(x + 1, y + 1);
  };
  double gxx = 0, gxy = 0, gyy = 0;
  for (int j = -half_window; j <= half_window; ++j) {
    for (int i = -half_window; i <= half_window; ++i) {
      const int x = cu + i, y = cv + j;
      const double gx = 0.5 * (sample(x + 1, y) - sample(x - 1, y));
      const double gy = 0.5 * (sample(x, y + 1) - sample(x, y - 1));
      gxx += gx * gx;
      gxy += gx * gy;
      gyy += gy * gy;
    }
  }
  out.G << gxx, gxy, gxy, gyy;
  // Closed-form eigen-decomposition of the symmetric 2×2.
  const double mean = 0.5 * (gxx + gyy);
  const double radius = std::hypot(0.5 * (gxx - gyy), gxy);
  out.lambda_max = mean + radius;
  out.lambda_min = mean - radius;
  out.theta_rad = 0.5 * std::atan2(2.0 * gxy, gxx - gyy);
  if (!(out.lambda_min > 1e-9 * std::max(1.0, out.lambda_max))) {
    out.lambda_min = 0.0;  // flat or a perfect edge: no usable track
    return out;
  }
  const double c = std::cos(out.theta_rad), s = std::sin(out.theta_rad);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  const double var_i = intensity_sigma * intensity_sigma;
  const Eigen::Vector2d sigma_se2(var_i / out.lambda_max, var_i / out.lambda_min);
  out.covariance = R * sigma_se2.asDiagonal() * R.transpose() +
                   Eigen::Matrix2d::Identity() * (min_sigma_px * min_sigma_px);
  return out;
}

}  // namespace gauntlet::estimator::visual
