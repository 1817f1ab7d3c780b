// The stereo visual odometry engine of Super Odometry (DESIGN §4, the
// paper's visual adaptive feature selection and relative pose prior). Per
// stereo pair (left and right 8-bit grey images of a rectified rig):
//   1. photometric adaptation: the left image's gain is matched to the
//      previous frame's (exposure compensation: auto-exposure moves the grey
//      levels KLT assumes constant), then CLAHE so dim, flat images still
//      yield corners;
//   2. tracking: the keyframe's features are tracked from the previous frame
//      by pyramidal KLT, started where the predicted relative pose (the IMU's
//      rotation and the last velocity) puts their landmarks, kept only when
//      tracking back lands within `fb_max_px` of where they started;
//   3. each track's covariance from its tracking Hessian,
//      Σ_2D,θ = R_θ Σ_SE(2) R_θᵀ (feature_covariance.h); adaptive feature
//      selection keeps the informative, well-conditioned ones (λ_min and
//      anisotropy bounds, then the best per image cell so they stay spread);
//   4. PnP with RANSAC on the keyframe's landmarks, then a refinement in
//      Ceres weighted by each feature's covariance (robust loss); the
//      relative pose T_KC (current left camera in the keyframe's) with its
//      6×6 covariance (Gauss-Newton, at the solution) and quality figures;
//   5. a new keyframe when too few landmarks survive: corners with a
//      spatial spread (a grid, one detector pass), matched into the right
//      image by KLT along the epipolar row, triangulated from the disparity.
//
// OpenCV and Ceres stay inside the library: nothing of them appears here.
//
// Frames: C the left camera of the current frame, K the left camera of the
// keyframe (OpenCV's axes: x right, y down, z forward). Covariances are in
// the right-perturbation tangent of T_KC, 6-axis order [x y z roll pitch yaw]
// about C's axes: T_KC · MakePose(ExpSO3(δ_rot), δ_trans).
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/axes.h"
#include "gauntlet/core/error.h"
#include "gauntlet/core/frames.h"
#include "gauntlet/core/time.h"

namespace gauntlet::estimator::visual {

// A rectified stereo rig: both cameras share the intrinsics and the
// orientation; the right one sits baseline_m along +x of the left. The
// delivered images may carry radial-tangential distortion (OpenCV's model);
// features are undistorted before geometry.
struct StereoRig {
  int width = 0, height = 0;   // px
  double fx = 0, fy = 0;       // px
  double cx = 0, cy = 0;       // px
  double k1 = 0, k2 = 0, p1 = 0, p2 = 0, k3 = 0;
  double baseline_m = 0.0;     // m, > 0

  // Throws InputError naming the field, value and rule.
  void Validate(std::string_view path = "camera") const;
};

// Everything a scenario can set (the `vio` estimator's visual parameters).
struct VisualOdometryParams {
  // 1. Photometric adaptation.
  bool exposure_compensation = true;
  bool clahe = true;
  double clahe_clip_limit = 3.0;   // OpenCV's clip limit, > 0
  int clahe_tiles = 8;             // tiles per image side, ≥ 1

  // Detection: Shi-Tomasi corners spread over a grid.
  int max_features = 400;          // landmarks a keyframe aims for
  int grid_cols = 8, grid_rows = 6;
  double corner_quality = 0.01;   // Shi-Tomasi quality level, relative to the best corner, (0, 1)
  double min_corner_distance_px = 10.0;

  // 2. Tracking.
  int klt_window_px = 21;          // odd
  int klt_levels = 4;              // pyramid levels above the image without a motion prediction
  int klt_levels_predicted = 2;    // with one: the tracks start within pixels of their match
  double fb_max_px = 0.5;          // forward-backward gate, px
  double stereo_max_row_px = 1.0;  // rectified: a stereo match lies on the same row, px
  double min_disparity_px = 0.5;   // nearer than fx b / d_min only
  double max_depth_m = 40.0;
  // σ of a stereo disparity, px: each landmark's depth uncertainty, which
  // enters its reprojection covariance along the epipolar line.
  double disparity_sigma_px = 0.3;

  // 3. Feature covariance and adaptive feature selection.
  bool adaptive_feature_selection = true;
  double intensity_sigma = 2.0;    // σ_I, grey levels
  // The floor of a track's position σ, px: KLT's own resolution on these
  // renders and the landmark's triangulation error seen from the current
  // frame (the reprojection RMS of the inliers is 0.5-0.7 px in `office`).
  double min_sigma_px = 0.5;
  int covariance_half_window = 4;  // window of the tracking Hessian, px
  // A track is kept when λ_min(G) ≥ this (grey levels² summed over the
  // window) and λ_max/λ_min ≤ max_anisotropy (an edge slides along itself).
  double min_eigenvalue = 2000.0;
  double max_anisotropy = 25.0;
  int max_selected = 200;          // features used by the solve at most

  // 4. Pose.
  double ransac_threshold_px = 2.0;
  int ransac_iterations = 100;
  int min_inliers = 12;            // fewer: the frame gives no pose
  double huber_sigmas = 2.0;       // robust loss scale in whitened units
  int max_refine_iterations = 10;

  // 5. Keyframes: a new one when fewer landmarks than this are tracked.
  int keyframe_min_tracked = 40;

  // Throws InputError naming the field, value and rule.
  void Validate(std::string_view path = "estimator.params") const;
};

enum class VisualStatus {
  kKeyframe,      // the frame started a keyframe (no relative pose yet)
  kOk,            // a relative pose to the keyframe
  kLost,          // too few inliers: no pose; the next frame starts a keyframe
};
std::string_view ToString(VisualStatus status);

// What one stereo pair gave.
struct VisualOdometryResult {
  VisualStatus status = VisualStatus::kLost;
  Pose T_KC = Pose::Identity();                       // current left camera in the keyframe's
  Matrix6d covariance = Matrix6d::Zero();             // of T_KC (tangent of the file comment)
  Matrix6d information = Matrix6d::Zero();            // its inverse, Gauss-Newton Jᵀ W J
  Vector6d information_eigenvalues = Vector6d::Zero();  // ascending, after whitening units (m, rad)
  std::int64_t keyframe_id = -1;                      // the keyframe T_KC refers to
  bool new_keyframe = false;   // this frame is now the keyframe (T_KC then refers to the old one)
  // Counts.
  int detected = 0;            // corners found for a new keyframe
  int stereo_matched = 0;      // triangulated landmarks of a new keyframe
  int tracked = 0;             // landmarks that survived KLT and the forward-backward check
  int selected = 0;            // kept by the adaptive feature selection
  int inliers = 0;             // PnP inliers used by the refinement
  double reprojection_rms_px = 0.0;  // of the inliers after refinement
  double mean_intensity = 0.0;       // of the raw left image, grey levels
  double exposure_gain = 1.0;        // applied by the exposure compensation
  // Wall time of the stages, s (not deterministic).
  double photometric_s = 0.0, tracking_s = 0.0, pose_s = 0.0, keyframe_s = 0.0;
};

class StereoVisualOdometry {
 public:
  StereoVisualOdometry(const StereoRig& rig, const VisualOdometryParams& params);
  ~StereoVisualOdometry();
  StereoVisualOdometry(const StereoVisualOdometry&) = delete;
  StereoVisualOdometry& operator=(const StereoVisualOdometry&) = delete;

  // Processes one stereo pair taken at t. `T_PC_predicted`, when given, is
  // the predicted motion from the previous frame's left camera P to this one
  // (from the IMU); it starts the tracks and the pose search. Throws
  // InputError for images of the wrong size.
  VisualOdometryResult Process(Timestamp t, const std::uint8_t* left, const std::uint8_t* right,
                               const std::optional<Pose>& T_PC_predicted);

  // Forces the next frame to start a keyframe (after the caller lost track).
  void RequestKeyframe();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gauntlet::estimator::visual
