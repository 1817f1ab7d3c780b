// The LiDAR-inertial odometry: the first two levels of Super Odometry's
// hierarchy (DESIGN §4). One class serves two estimator types:
// `super_odometry`, with its adaptations switched on, and
// `lio_no_adaptation`, the same code with every adaptation off, so the
// baseline is never a weakened copy.
//
// Per IMU sample the state [R_WI, v, p, b_g, b_a] is propagated by Forster
// preintegration from the last update and published with its covariance.
// Per scan of the chosen LiDAR:
//   1. preprocess: drop returns outside the range limits and, with the
//      obscurant filter, returns from smoke, fog and dust (lidar_preprocess.h);
//   2. deskew into the sensor frame at the latest IMU time with the
//      propagated poses of the sweep;
//   3. measure the scale of the surroundings and choose the scan voxel and the
//      neighbour radius from it (adaptive scale), then voxel-downsample;
//   4. associate at the inertial prediction; from the point-to-plane
//      correspondences compute the six confidences γ and the Gelfand matrix
//      (adaptive state direction, lidar_observability.h);
//   5. solve scan-to-map in Ceres (scan_registration.h) jointly with the
//      inertial prediction as a pose prior whose information is the inverse
//      of the propagated pose covariance. Correspondences are point-to-plane,
//      point-to-line or point-to-point by the PCA shape of their map
//      neighbourhood (lines only for edge points, by scan-line curvature), weighted by w_plane, w_line, w_point (adaptive feature
//      selection; each normalised by its largest possible value, 1/2, 1 and
//      1/3, so an ideal feature of any kind weighs 1). Axes whose γ falls
//      below the threshold take LiDAR information scaled by γ and the
//      prior's by 1 − γ;
//   6. condition the full 15-state on the registered pose (Kalman: the
//      velocity and biases move through their covariance with the pose) and
//      insert the scan into the voxel maps, surfaces and edges apart (as
//      LOAM keeps them): a line fitted to a mixed neighbourhood is mostly a
//      ring's arc across a surface.
//
// Frames: W world, B body, I IMU, S LiDAR (core/frames.h); poses X_WB.
#pragma once

#include <deque>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/estimator/deskew.h"
#include "gauntlet/estimator/estimator.h"
#include "gauntlet/estimator/imu_preintegration.h"
#include "gauntlet/estimator/inertial_filter.h"
#include "gauntlet/estimator/lidar_observability.h"
#include "gauntlet/estimator/lidar_preprocess.h"
#include "gauntlet/estimator/scan_registration.h"
#include "gauntlet/estimator/voxel_map.h"

namespace gauntlet::estimator {

// Everything a scenario can set (estimator parameters, LioParamSpecs()).
struct LioParams {
  std::string lidar;  // the LiDAR to use; "" takes the first one

  // The adaptations; all four off is lio_no_adaptation.
  bool adaptive_feature_selection = true;  // PCA weights on the residuals
  bool adaptive_state_direction = true;    // γ-scaled information on weak axes
  bool obscurant_filter = true;            // drop returns from airborne obscurants
  bool adaptive_scale = true;              // scan voxel and radius follow the scene

  ObservabilityParams observability;
  ObscurantFilterParams obscurants;
  AdaptiveScaleParams scale;
  double scan_voxel_m = 0.5;        // scan downsampling voxel without adaptive scale, m
  double neighbour_radius_m = 1.0;  // KNN radius without adaptive scale, m
  // Points whose scan-line curvature (ComputeScanLineShape) exceeds this,
  // and whose offset from their ring neighbours exceeds edge_noise_factor
  // times the LiDAR's range noise, are edges, matched to map lines; the rest
  // are surfaces, matched to planes. Curvature in [0, 1]; 0.25 is a bend of
  // about 30° along the ring. The factor 4 keeps a point of a plane (offset
  // about σ) out at 4σ.
  double edge_curvature = 0.25;
  double edge_noise_factor = 4.0;
  // A correspondence farther than this from its map feature is dropped, m.
  double max_correspondence_m = 1.0;
  VoxelMapParams map;
  // The solve; re-association stops once a solve moves the pose by less than
  // 0.1 mm and 0.1 mrad (the inertial prediction is within millimetres, so
  // two associations usually suffice).
  ScanRegistrationParams registration = [] {
    ScanRegistrationParams r;
    r.outer_step_tolerance = 1e-4;
    return r;
  }();
  // Seconds of IMU data at the start used to initialise the gyro and
  // accelerometer biases when the robot starts at rest; 0 disables it.
  double static_init_s = 0.5;
};

// The parameters an estimator type accepts; `adaptive` adds the four
// adaptation switches (super_odometry), without them every adaptation is off
// (lio_no_adaptation).
std::vector<ParamSpec> LioParamSpecs(bool adaptive);

// The parameters from a validated map (ParamSpecs' defaults filled in).
// Throws InputError naming the parameter when a combination is invalid.
LioParams LioParamsFrom(const ParamMap& params, bool adaptive);

class LidarInertialOdometry final : public Estimator {
 public:
  // Throws InputError if the context has no LiDAR, or not the named one, or
  // a parameter fails its Validate().
  LidarInertialOdometry(std::string name, const LioParams& params, const EstimatorContext& context);

  std::string_view name() const override { return name_; }
  void AddImu(const ImuSample& sample) override;
  void AddLidar(const LidarScan& scan) override;
  StateEstimate Estimate() const override;
  const DiagnosticsTable* UpdateDiagnostics() const override { return &diagnostics_; }
  const DiagnosticsTable* UpdateTiming() const override { return &timing_; }

 private:
  // Starts the sweep poses again at the filter's restart.
  void RestartSweep();
  // Correspondences of the downsampled scan at a body pose hypothesis;
  // `planes` (optional) receives the point-to-plane ones for the
  // observability analysis.
  Correspondences Associate(const Pose& X_WB, double radius_m,
                            std::vector<PlaneCorrespondence>* planes) const;

  std::string name_;
  LioParams params_;
  EstimatorContext context_;
  LidarCalibration lidar_;

  InertialFilter inertial_;
  // X_WS at each IMU sample since the last restart of the propagation (for
  // deskew), and the filter's restart count they follow.
  std::deque<StampedPose> sweep_poses_;
  int sweep_resets_ = -1;

  // The maps' frame O: the start position, z up, x along the start heading.
  Pose X_WO_ = Pose::Identity();
  Pose X_OW_ = Pose::Identity();
  VoxelMap map_;       // surface points: planes, in O
  VoxelMap edge_map_;  // edge points: lines, in O
  // The downsampled scan being registered, sensor frame: surface and edge points.
  std::vector<Eigen::Vector3d> scan_S_;
  std::vector<Eigen::Vector3d> edges_S_;
  DiagnosticsTable diagnostics_;
  DiagnosticsTable timing_;
};

}  // namespace gauntlet::estimator
