#include "gauntlet/estimator/visual/stereo_visual_odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <ceres/ceres.h>
#include <ceres/rotation.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/core/eigen.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/video/tracking.hpp>

#include "gauntlet/estimator/visual/feature_covariance.h"

namespace gauntlet::estimator::visual {
namespace {

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// The grey level the exposure compensation brings every frame's mean to:
// mid-grey of an 8-bit image with gamma (the camera's auto-exposure aims
// near it too).
constexpr double kTargetMean = 110.0;
// The compensation never amplifies or attenuates beyond this factor: a black
// frame stays black instead of turning its read noise into texture.
constexpr double kMaxGain = 8.0;

// The stereo search: an 11×11 patch, correlation at least 0.8, depths from
// 0.25 m (a camera low on a robot sees the floor from about 0.5 m).
constexpr int kStereoPatchHalf = 5;
constexpr double kMinStereoScore = 0.8;
constexpr double kMinStereoDepth_m = 0.25;

// T ⊞ δ = T · MakePose(ExpSO3(δ_rot), δ_trans) (the tangent of the header).
Pose Plus(const Pose& T, const Vector6d& d) { return T * MakePose(ExpSO3(d.tail<3>()), d.head<3>()); }

// The whitened reprojection error of one landmark for a perturbation δ of
// the current camera in the keyframe: T_KC = T0 ⊞ δ, the landmark in C is
// Exp(φ)ᵀ (q − ρ) with q = T0⁻¹ P_K.
struct Reprojection {
  Eigen::Vector3d q;    // landmark in the linearisation camera C0, m
  Eigen::Vector2d uv;   // observed undistorted pixel
  Eigen::Matrix2d W;    // whitening: Wᵀ W = Σ⁻¹
  double fx, fy, cx, cy;

  template <typename T>
  bool operator()(const T* const delta, T* residual) const {
    const T v[3] = {T(q.x()) - delta[0], T(q.y()) - delta[1], T(q.z()) - delta[2]};
    const T minus_phi[3] = {-delta[3], -delta[4], -delta[5]};
    T p[3];
    ceres::AngleAxisRotatePoint(minus_phi, v, p);
    if (p[2] < T(1e-3)) p[2] = T(1e-3);
    const T e0 = T(fx) * p[0] / p[2] + T(cx) - T(uv.x());
    const T e1 = T(fy) * p[1] / p[2] + T(cy) - T(uv.y());
    residual[0] = T(W(0, 0)) * e0 + T(W(0, 1)) * e1;
    residual[1] = T(W(1, 0)) * e0 + T(W(1, 1)) * e1;
    return true;
  }
};

void Require(bool ok, std::string_view path, const char* field, double value, const char* rule) {
  if (!ok) throw InputError(std::string(path) + "." + field + " = " + FormatNumber(value) + ": " + rule);
}

}  // namespace

void StereoRig::Validate(std::string_view path) const {
  Require(width > 0, path, "width", width, "must be > 0");
  Require(height > 0, path, "height", height, "must be > 0");
  Require(fx > 0 && std::isfinite(fx), path, "fx", fx, "must be finite and > 0");
  Require(fy > 0 && std::isfinite(fy), path, "fy", fy, "must be finite and > 0");
  Require(std::isfinite(cx), path, "cx", cx, "must be finite");
  Require(std::isfinite(cy), path, "cy", cy, "must be finite");
  Require(baseline_m > 0 && std::isfinite(baseline_m), path, "baseline_m", baseline_m,
          "must be finite and > 0 (a stereo rig)");
}

void VisualOdometryParams::Validate(std::string_view path) const {
  Require(clahe_clip_limit > 0, path, "clahe_clip_limit", clahe_clip_limit, "must be > 0");
  Require(clahe_tiles >= 1, path, "clahe_tiles", clahe_tiles, "must be >= 1");
  Require(max_features >= 8, path, "max_features", max_features, "must be >= 8");
  Require(grid_cols >= 1, path, "grid_cols", grid_cols, "must be >= 1");
  Require(grid_rows >= 1, path, "grid_rows", grid_rows, "must be >= 1");
  Require(corner_quality > 0 && corner_quality < 1, path, "corner_quality", corner_quality, "must be in (0, 1)");
  Require(min_corner_distance_px >= 1, path, "min_corner_distance_px", min_corner_distance_px, "must be >= 1");
  Require(klt_window_px >= 5 && klt_window_px % 2 == 1, path, "klt_window_px", klt_window_px, "must be odd and >= 5");
  Require(klt_levels >= 0 && klt_levels <= 6, path, "klt_levels", klt_levels, "must be in [0, 6]");
  Require(klt_levels_predicted >= 0 && klt_levels_predicted <= 6, path, "klt_levels_predicted", klt_levels_predicted,
          "must be in [0, 6]");
  Require(fb_max_px > 0, path, "fb_max_px", fb_max_px, "must be > 0");
  Require(stereo_max_row_px > 0, path, "stereo_max_row_px", stereo_max_row_px, "must be > 0");
  Require(min_disparity_px > 0, path, "min_disparity_px", min_disparity_px, "must be > 0");
  Require(max_depth_m > 0, path, "max_depth_m", max_depth_m, "must be > 0");
  Require(disparity_sigma_px > 0, path, "disparity_sigma_px", disparity_sigma_px, "must be > 0");
  Require(intensity_sigma > 0, path, "intensity_sigma", intensity_sigma, "must be > 0");
  Require(min_sigma_px >= 0, path, "min_sigma_px", min_sigma_px, "must be >= 0");
  Require(covariance_half_window >= 1, path, "covariance_half_window", covariance_half_window, "must be >= 1");
  Require(min_eigenvalue >= 0, path, "min_eigenvalue", min_eigenvalue, "must be >= 0");
  Require(max_anisotropy >= 1, path, "max_anisotropy", max_anisotropy, "must be >= 1");
  Require(max_selected >= 6, path, "max_selected", max_selected, "must be >= 6");
  Require(ransac_threshold_px > 0, path, "ransac_threshold_px", ransac_threshold_px, "must be > 0");
  Require(ransac_iterations >= 10, path, "ransac_iterations", ransac_iterations, "must be >= 10");
  Require(min_inliers >= 6, path, "min_inliers", min_inliers, "must be >= 6");
  Require(huber_sigmas > 0, path, "huber_sigmas", huber_sigmas, "must be > 0");
  Require(max_refine_iterations >= 1, path, "max_refine_iterations", max_refine_iterations, "must be >= 1");
  Require(keyframe_min_tracked >= min_inliers, path, "keyframe_min_tracked", keyframe_min_tracked,
          ("must be >= min_inliers (" + FormatNumber(min_inliers) + ")").c_str());
}

std::string_view ToString(VisualStatus status) {
  switch (status) {
    case VisualStatus::kKeyframe: return "keyframe";
    case VisualStatus::kOk: return "ok";
    case VisualStatus::kLost: return "lost";
  }
  return "?";
}

struct StereoVisualOdometry::Impl {
  StereoRig rig;
  VisualOdometryParams params;
  cv::Mat K;                 // 3×3 intrinsics (CV_64F)
  cv::Mat distortion;        // 1×5, empty when the images are undistorted
  cv::Ptr<cv::CLAHE> clahe;
  cv::Size window;

  // The previous frame: its processed left image pyramid.
  std::vector<cv::Mat> prev_pyramid;
  bool have_prev = false;
  // The keyframe's landmarks and where each was seen in the previous frame.
  std::int64_t keyframe_id = -1;
  std::vector<Eigen::Vector3d> landmarks_K;
  std::vector<double> disparities;  // of each landmark at its keyframe, px
  std::vector<cv::Point2f> prev_points;
  Pose T_KP = Pose::Identity();   // the previous frame's camera in the keyframe
  Pose T_PC_last = Pose::Identity();  // the last frame-to-frame motion (constant velocity)
  bool keyframe_requested = false;

  // Scratch buffers reused from frame to frame.
  cv::Mat left_processed, right_processed;

  Impl(const StereoRig& r, const VisualOdometryParams& p) : rig(r), params(p) {
    K = (cv::Mat_<double>(3, 3) << rig.fx, 0, rig.cx, 0, rig.fy, rig.cy, 0, 0, 1);
    if (rig.k1 != 0 || rig.k2 != 0 || rig.p1 != 0 || rig.p2 != 0 || rig.k3 != 0) {
      distortion = (cv::Mat_<double>(1, 5) << rig.k1, rig.k2, rig.p1, rig.p2, rig.k3);
    }
    clahe = cv::createCLAHE(params.clahe_clip_limit, cv::Size(params.clahe_tiles, params.clahe_tiles));
    window = cv::Size(params.klt_window_px, params.klt_window_px);
  }

  // The grid cell of a pixel, row-major.
  std::size_t CellOf(const cv::Point2f& c) const {
    const int gx = std::clamp(static_cast<int>(c.x * params.grid_cols / rig.width), 0, params.grid_cols - 1);
    const int gy = std::clamp(static_cast<int>(c.y * params.grid_rows / rig.height), 0, params.grid_rows - 1);
    return static_cast<std::size_t>(gy * params.grid_cols + gx);
  }

  // 1. The exposure compensation's gain: the left image's mean to a fixed
  // grey level (both cameras share the exposure, so the right takes it too).
  double ExposureGain(double mean) const {
    return params.exposure_compensation
               ? std::clamp(kTargetMean / std::max(mean, 1e-3), 1.0 / kMaxGain, kMaxGain)
               : 1.0;
  }
  // The gain, then CLAHE.
  void Photometric(const cv::Mat& raw, cv::Mat& out, double gain) const {
    if (gain != 1.0) {
      raw.convertTo(out, CV_8U, gain);
    } else {
      raw.copyTo(out);
    }
    if (params.clahe) clahe->apply(out, out);
  }

  std::vector<cv::Point2f> Undistort(const std::vector<cv::Point2f>& pts) const {
    if (distortion.empty() || pts.empty()) return pts;
    std::vector<cv::Point2f> out;
    cv::undistortPoints(pts, out, K, distortion, cv::noArray(), K);
    return out;
  }

  // Pixels of keyframe landmarks seen from the camera at T_KC (with the lens).
  std::vector<cv::Point2f> Project(const std::vector<Eigen::Vector3d>& P_K, const Pose& T_KC) const {
    const Pose T_CK = T_KC.inverse();
    std::vector<cv::Point2f> out(P_K.size());
    if (distortion.empty()) {
      for (std::size_t i = 0; i < P_K.size(); ++i) {
        const Eigen::Vector3d p = T_CK * P_K[i];
        const double z = std::max(p.z(), 1e-3);
        out[i] = cv::Point2f(static_cast<float>(rig.fx * p.x() / z + rig.cx),
                             static_cast<float>(rig.fy * p.y() / z + rig.cy));
      }
      return out;
    }
    std::vector<cv::Point3f> obj;
    obj.reserve(P_K.size());
    for (const auto& P : P_K) {
      const Eigen::Vector3d p = T_CK * P;
      obj.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(std::max(p.z(), 1e-3)));
    }
    cv::projectPoints(obj, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), K, distortion, out);
    return out;
  }

  // 5. A new keyframe from the current processed pair.
  void StartKeyframe(const cv::Mat& left, const cv::Mat& right, VisualOdometryResult& result) {
    std::vector<cv::Point2f> corners;
    cv::goodFeaturesToTrack(left, corners, 4 * params.max_features, params.corner_quality,
                            params.min_corner_distance_px);
    result.detected = static_cast<int>(corners.size());
    // Spread: the strongest corners of each grid cell first, then the rest
    // by strength (goodFeaturesToTrack returns them strongest first).
    const int cells = params.grid_cols * params.grid_rows;
    const int quota = std::max(1, params.max_features / cells);
    std::vector<int> count(static_cast<std::size_t>(cells), 0);
    std::vector<cv::Point2f> chosen, rest;
    // With fewer features than cells (quota 1) the first pass stops at the
    // cap too; otherwise quota × cells ≤ max_features never reaches it.
    for (const cv::Point2f& c : corners) {
      int& n = count[CellOf(c)];
      const bool take = n < quota && static_cast<int>(chosen.size()) < params.max_features;
      (take ? chosen : rest).push_back(c);
      if (take) ++n;
    }
    for (const cv::Point2f& c : rest) {
      if (static_cast<int>(chosen.size()) >= params.max_features) break;
      chosen.push_back(c);
    }
    // Stereo: the rig is rectified, so the match lies on the same row. A
    // zero-mean normalised cross-correlation search along it finds the
    // disparity (KLT alone slips between the floor's look-alike blobs at
    // large disparities), KLT refines it to sub-pixel, and tracking back
    // must land where it started.
    landmarks_K.clear();
    disparities.clear();
    prev_points.clear();
    const int half = kStereoPatchHalf;
    const int max_disparity = static_cast<int>(std::ceil(rig.fx * rig.baseline_m / kMinStereoDepth_m));
    std::vector<cv::Point2f> seeds, guesses;
    cv::Mat scores;
    for (const cv::Point2f& c : chosen) {
      const int u = static_cast<int>(std::lround(c.x)), v = static_cast<int>(std::lround(c.y));
      if (u - half < 0 || v - half < 0 || u + half >= rig.width || v + half >= rig.height) continue;
      const int lo = std::max(half, u - max_disparity);
      if (u - lo < 1) continue;
      const cv::Mat patch = left(cv::Rect(u - half, v - half, 2 * half + 1, 2 * half + 1));
      const cv::Mat strip = right(cv::Rect(lo - half, v - half, u - lo + 2 * half + 1, 2 * half + 1));
      cv::matchTemplate(strip, patch, scores, cv::TM_CCOEFF_NORMED);
      cv::Point best;
      double best_score = 0.0;
      cv::minMaxLoc(scores, nullptr, &best_score, nullptr, &best);
      if (!(best_score >= kMinStereoScore)) continue;
      seeds.push_back(c);
      guesses.emplace_back(static_cast<float>(lo + best.x) + (c.x - static_cast<float>(u)), c.y);
    }
    if (!seeds.empty()) {
      std::vector<cv::Point2f> in_right = guesses, back = seeds;
      std::vector<std::uint8_t> status, status_back;
      std::vector<float> err;
      const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
      cv::calcOpticalFlowPyrLK(left, right, seeds, in_right, status, err, window, 1, criteria,
                               cv::OPTFLOW_USE_INITIAL_FLOW);
      cv::calcOpticalFlowPyrLK(right, left, in_right, back, status_back, err, window, 1, criteria,
                               cv::OPTFLOW_USE_INITIAL_FLOW);
      const std::vector<cv::Point2f> l = Undistort(seeds), r = Undistort(in_right);
      for (std::size_t i = 0; i < seeds.size(); ++i) {
        if (!status[i] || !status_back[i] || cv::norm(back[i] - seeds[i]) > params.fb_max_px) continue;
        if (std::abs(l[i].y - r[i].y) > params.stereo_max_row_px) continue;
        const double d = l[i].x - r[i].x;
        if (d < params.min_disparity_px) continue;
        const double z = rig.fx * rig.baseline_m / d;
        if (z > params.max_depth_m) continue;
        landmarks_K.emplace_back((l[i].x - rig.cx) * z / rig.fx, (l[i].y - rig.cy) * z / rig.fy, z);
        disparities.push_back(d);
        prev_points.push_back(seeds[i]);
      }
    }
    result.stereo_matched = static_cast<int>(landmarks_K.size());
    ++keyframe_id;
    result.new_keyframe = true;
    T_KP = Pose::Identity();
    keyframe_requested = false;
  }
};

StereoVisualOdometry::StereoVisualOdometry(const StereoRig& rig, const VisualOdometryParams& params) {
  rig.Validate();
  params.Validate();
  impl_ = std::make_unique<Impl>(rig, params);
}

StereoVisualOdometry::~StereoVisualOdometry() = default;

void StereoVisualOdometry::RequestKeyframe() { impl_->keyframe_requested = true; }

VisualOdometryResult StereoVisualOdometry::Process(Timestamp /*t*/, const std::uint8_t* left,
                                                   const std::uint8_t* right,
                                                   const std::optional<Pose>& T_PC_predicted) {
  Impl& s = *impl_;
  const VisualOdometryParams& p = s.params;
  if (left == nullptr || right == nullptr) throw InputError("visual odometry: a stereo pair needs both images");
  VisualOdometryResult result;
  const auto t0 = Clock::now();
  // The images are borrowed, not copied (cv::Mat over the caller's pixels).
  const cv::Mat raw_left(s.rig.height, s.rig.width, CV_8UC1, const_cast<std::uint8_t*>(left));
  const cv::Mat raw_right(s.rig.height, s.rig.width, CV_8UC1, const_cast<std::uint8_t*>(right));
  result.mean_intensity = cv::mean(raw_left)[0];
  // One gain for both cameras (they share the exposure): the left's.
  result.exposure_gain = s.ExposureGain(result.mean_intensity);
  s.Photometric(raw_left, s.left_processed, result.exposure_gain);
  s.Photometric(raw_right, s.right_processed, result.exposure_gain);
  std::vector<cv::Mat> pyramid;
  cv::buildOpticalFlowPyramid(s.left_processed, pyramid, s.window, p.klt_levels);
  const auto t1 = Clock::now();
  result.photometric_s = Seconds(t0, t1);

  result.keyframe_id = s.keyframe_id;
  const Pose T_PC_pred = T_PC_predicted.value_or(s.T_PC_last);
  if (s.have_prev && !s.landmarks_K.empty() && !s.keyframe_requested) {
    // 2. Track from the previous frame, started at the predicted pixels.
    const Pose T_KC_pred = s.T_KP * T_PC_pred;
    std::vector<cv::Point2f> cur = s.Project(s.landmarks_K, T_KC_pred);
    for (cv::Point2f& c : cur) {
      c.x = std::clamp(c.x, 0.0f, static_cast<float>(s.rig.width - 1));
      c.y = std::clamp(c.y, 0.0f, static_cast<float>(s.rig.height - 1));
    }
    std::vector<std::uint8_t> status, status_back;
    std::vector<float> err;
    const cv::TermCriteria criteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 30, 0.01);
    const int levels = T_PC_predicted ? std::min(p.klt_levels_predicted, p.klt_levels) : p.klt_levels;
    cv::calcOpticalFlowPyrLK(s.prev_pyramid, pyramid, s.prev_points, cur, status, err, s.window, levels, criteria,
                             cv::OPTFLOW_USE_INITIAL_FLOW);
    std::vector<cv::Point2f> back = s.prev_points;
    cv::calcOpticalFlowPyrLK(pyramid, s.prev_pyramid, cur, back, status_back, err, s.window, levels, criteria,
                             cv::OPTFLOW_USE_INITIAL_FLOW);
    std::vector<Eigen::Vector3d> kept_landmarks;
    std::vector<double> kept_disparities;
    std::vector<cv::Point2f> kept_points;
    std::vector<FeatureCovariance> covariances;
    const GreyView view{s.left_processed.data, s.rig.width, s.rig.height, static_cast<int>(s.left_processed.step)};
    for (std::size_t i = 0; i < cur.size(); ++i) {
      if (!status[i] || !status_back[i] || cv::norm(back[i] - s.prev_points[i]) > p.fb_max_px) continue;
      if (cur[i].x < 0 || cur[i].y < 0 || cur[i].x > s.rig.width - 1 || cur[i].y > s.rig.height - 1) continue;
      kept_landmarks.push_back(s.landmarks_K[i]);
      kept_disparities.push_back(s.disparities[i]);
      kept_points.push_back(cur[i]);
      covariances.push_back(ComputeFeatureCovariance(view, cur[i].x, cur[i].y, p.covariance_half_window,
                                                     p.intensity_sigma, p.min_sigma_px));
    }
    result.tracked = static_cast<int>(kept_points.size());

    // 3. Adaptive feature selection: informative, well-conditioned tracks,
    // the best (largest λ_min) of each grid cell first.
    std::vector<std::size_t> candidates;
    for (std::size_t i = 0; i < kept_points.size(); ++i) {
      if (!p.adaptive_feature_selection ||
          (covariances[i].ok() && covariances[i].lambda_min >= p.min_eigenvalue &&
           covariances[i].anisotropy() <= p.max_anisotropy)) {
        candidates.push_back(i);
      }
    }
    std::vector<std::size_t> selected;
    if (p.adaptive_feature_selection) {
      std::stable_sort(candidates.begin(), candidates.end(), [&](std::size_t a, std::size_t b) {
        return covariances[a].lambda_min > covariances[b].lambda_min;
      });
      const int cells = p.grid_cols * p.grid_rows;
      const int quota = std::max(1, p.max_selected / cells);
      std::vector<int> count(static_cast<std::size_t>(cells), 0);
      std::vector<std::size_t> rest;
      for (std::size_t i : candidates) {
        const cv::Point2f& c = kept_points[i];
        int& n = count[s.CellOf(c)];
        if (n < quota && static_cast<int>(selected.size()) < p.max_selected) {
          selected.push_back(i);
          ++n;
        } else {
          rest.push_back(i);
        }
      }
      for (std::size_t i : rest) {
        if (static_cast<int>(selected.size()) >= p.max_selected) break;
        selected.push_back(i);
      }
      std::sort(selected.begin(), selected.end());
    } else {
      selected = candidates;
    }
    result.selected = static_cast<int>(selected.size());
    const auto t2 = Clock::now();
    result.tracking_s = Seconds(t1, t2);

    // 4. PnP with RANSAC from the prediction, then the weighted refinement.
    if (result.selected >= p.min_inliers) {
      std::vector<cv::Point3f> object;
      std::vector<cv::Point2f> image;
      for (std::size_t i : selected) {
        object.emplace_back(static_cast<float>(kept_landmarks[i].x()), static_cast<float>(kept_landmarks[i].y()),
                            static_cast<float>(kept_landmarks[i].z()));
        image.push_back(kept_points[i]);
      }
      image = s.Undistort(image);
      const Pose T_CK_pred = T_KC_pred.inverse();
      cv::Mat R_cv, rvec, tvec;
      cv::eigen2cv(Eigen::Matrix3d(T_CK_pred.linear()), R_cv);
      cv::Rodrigues(R_cv, rvec);
      cv::eigen2cv(Eigen::Vector3d(T_CK_pred.translation()), tvec);
      std::vector<int> inliers;
      const bool ok = cv::solvePnPRansac(object, image, s.K, cv::noArray(), rvec, tvec, true, p.ransac_iterations,
                                         static_cast<float>(p.ransac_threshold_px), 0.99, inliers,
                                         cv::SOLVEPNP_ITERATIVE);
      if (ok && static_cast<int>(inliers.size()) >= p.min_inliers) {
        cv::Rodrigues(rvec, R_cv);
        Eigen::Matrix3d R;
        Eigen::Vector3d tr;
        cv::cv2eigen(R_cv, R);
        cv::cv2eigen(tvec, tr);
        const Pose T0 = MakePose(R, tr).inverse();  // T_KC from PnP
        const Pose T0_inv = T0.inverse();
        std::vector<Reprojection> terms;
        for (int k : inliers) {
          const std::size_t i = selected[static_cast<std::size_t>(k)];
          Reprojection r;
          r.q = T0_inv * kept_landmarks[i];
          r.uv = Eigen::Vector2d(image[static_cast<std::size_t>(k)].x, image[static_cast<std::size_t>(k)].y);
          Eigen::Matrix2d cov =
              p.adaptive_feature_selection && covariances[i].ok() ? covariances[i].covariance : Eigen::Matrix2d::Identity();
          // The landmark's triangulation error: depth ∝ 1/d, so a disparity
          // error σ_d moves it along its keyframe ray by (σ_d / d) P_K,
          // which the current camera sees along the epipolar line.
          const double z = std::max(r.q.z(), 1e-3);
          Eigen::Matrix<double, 2, 3> Pi;
          Pi << s.rig.fx / z, 0, -s.rig.fx * r.q.x() / (z * z), 0, s.rig.fy / z, -s.rig.fy * r.q.y() / (z * z);
          const Eigen::Vector2d ray = Pi * (T0_inv.linear() * kept_landmarks[i]) * (p.disparity_sigma_px / kept_disparities[i]);
          cov += ray * ray.transpose();
          // Σ⁻¹ = Wᵀ W with W the transposed Cholesky factor of Σ⁻¹.
          const Eigen::Matrix2d info = cov.inverse();
          r.W = Eigen::LLT<Eigen::Matrix2d>(info).matrixU();
          if (!r.W.allFinite() || !r.q.allFinite() || r.q.z() <= 1e-3) continue;
          r.fx = s.rig.fx;
          r.fy = s.rig.fy;
          r.cx = s.rig.cx;
          r.cy = s.rig.cy;
          terms.push_back(r);
        }
        if (static_cast<int>(terms.size()) >= p.min_inliers) {
          Vector6d delta = Vector6d::Zero();
          ceres::Problem problem;
          for (const Reprojection& r : terms) {
            problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Reprojection, 2, 6>(new Reprojection(r)),
                                     new ceres::HuberLoss(p.huber_sigmas), delta.data());
          }
          ceres::Solver::Options options;
          options.linear_solver_type = ceres::DENSE_QR;
          options.max_num_iterations = p.max_refine_iterations;
          options.num_threads = 1;
          options.logging_type = ceres::SILENT;
          ceres::Solver::Summary summary;
          ceres::Solve(options, &problem, &summary);
          const Pose T_KC = Plus(T0, delta);
          // The Gauss-Newton information at the solution, with Huber's
          // weights: J = W Π [−I, [p]×] per landmark p in C.
          const Pose T_CK = T_KC.inverse();
          Matrix6d H = Matrix6d::Zero();
          double sq_sum = 0.0;
          for (const Reprojection& r : terms) {
            const Eigen::Vector3d pc = T_CK * (T0 * r.q);
            const double z = std::max(pc.z(), 1e-3);
            Eigen::Matrix<double, 2, 3> Pi;
            Pi << s.rig.fx / z, 0, -s.rig.fx * pc.x() / (z * z), 0, s.rig.fy / z, -s.rig.fy * pc.y() / (z * z);
            Eigen::Matrix<double, 3, 6> dp;
            dp << -Eigen::Matrix3d::Identity(), Skew(pc);
            const Eigen::Matrix<double, 2, 6> J = r.W * Pi * dp;
            const Eigen::Vector2d e(s.rig.fx * pc.x() / z + s.rig.cx - r.uv.x(), s.rig.fy * pc.y() / z + s.rig.cy - r.uv.y());
            sq_sum += e.squaredNorm();
            const double norm = (r.W * e).norm();
            const double w = norm <= p.huber_sigmas ? 1.0 : p.huber_sigmas / norm;
            H += w * J.transpose() * J;
          }
          H = 0.5 * (H + H.transpose());
          const Eigen::SelfAdjointEigenSolver<Matrix6d> eig(H);
          result.information = H;
          result.information_eigenvalues = eig.eigenvalues();
          result.inliers = static_cast<int>(terms.size());
          result.reprojection_rms_px = std::sqrt(sq_sum / static_cast<double>(terms.size()));
          if (summary.IsSolutionUsable() && eig.eigenvalues()(0) > 1e-9 * eig.eigenvalues()(5)) {
            result.status = VisualStatus::kOk;
            result.T_KC = T_KC;
            result.covariance = eig.eigenvectors() * eig.eigenvalues().cwiseInverse().asDiagonal() *
                                eig.eigenvectors().transpose();
          }
        }
      }
    }
    const auto t3 = Clock::now();
    result.pose_s = Seconds(t2, t3);
    // The surviving tracks carry on; the motion model follows the solution.
    s.landmarks_K = std::move(kept_landmarks);
    s.disparities = std::move(kept_disparities);
    s.prev_points = std::move(kept_points);
    if (result.status == VisualStatus::kOk) {
      s.T_PC_last = s.T_KP.inverse() * result.T_KC;
      s.T_KP = result.T_KC;
    } else {
      s.T_KP = T_KC_pred;
      s.T_PC_last = T_PC_pred;
    }
  }
  // 5. A new keyframe when the old one is spent (or on the first frame).
  const auto t4 = Clock::now();
  const bool first = s.keyframe_id < 0;
  if (first || s.keyframe_requested || result.status != VisualStatus::kOk ||
      static_cast<int>(s.landmarks_K.size()) < p.keyframe_min_tracked) {
    const VisualStatus before = result.status;
    s.StartKeyframe(s.left_processed, s.right_processed, result);
    if (before != VisualStatus::kOk) result.status = first ? VisualStatus::kKeyframe : before;
  }
  result.keyframe_s = Seconds(t4, Clock::now());
  s.prev_pyramid = std::move(pyramid);
  s.have_prev = true;
  return result;
}

}  // namespace gauntlet::estimator::visual
