// The LiDAR-inertial odometry with the visual engine: the first three levels
// of Super Odometry's hierarchy (DESIGN §4). One class serves three
// estimator types: `super_odometry`, with its adaptations switched on;
// `lio_no_adaptation`, the same code with every adaptation off, so the
// baseline is never a weakened copy; and `fixed_weight_fusion`, the same
// engines as super_odometry with fixed weights.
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
// Per stereo pair, with vision (visual_tracker.h): the visual engine's pose
// measurement is fused with the inertial prediction and conditions the
// state, so the next scan's prior carries it. The joint objective of the
// paper, Σ‖e_lidar‖² + Σ‖e_io‖² + Σ‖e_vo‖², is solved sequentially: the
// scan's solve sees the inertial and visual information as one prior, which
// on the axes the adaptive state direction flags weak is scaled by 1 − γ
// while the LiDAR's is scaled by γ. Vision's weight is its own covariance.
//
// Adaptive engine selection (engine_selection.h): per scan period each
// engine's weight per axis is its share of the exteroceptive information on
// that axis (the LiDAR's at the scan against vision's over the frames since
// the previous one); its contribution, the weight on the axis it helps most,
// feeds its switch. An engine switched off keeps running but its
// measurements are not applied, until its would-be contribution recovers.
// Without a camera the LiDAR's weight is 1 wherever it registers.
//
// The learned inertial engine (learned_inertial_engine.h), super_odometry's
// fourth level: at each 1 s window's end its mean body velocity v̂ enters as
// a velocity measurement of the state (InertialFilter::ConditionOnVelocity)
// weighted by its covariance and, per body axis, by the share of the window
// the exteroceptive engines left uncovered: β_i = 1 − ē_i, with ē_i the
// time-weighted coverage of axis i by applied LiDAR or visual updates. Each
// applied update covers every axis: a registration already holds the
// inertial prior on the axes the adaptive state direction flags, and the
// network is no better there (in the long corridor at 3 m/s, outside the
// training speeds, its velocity on the weak axis drifted 47-49 % where the
// LiDAR-inertial prior drifts 9 %). So the blend is soft on the way in and
// out of an outage, a window the LiDAR or vision covered whole gets no
// learned update at all, and with LiDAR and vision both gone the learned
// engine carries the estimate. A window covered on every axis (ē_i ≥ learned_label_coverage)
// labels the online LoRA adaptation: the fusion's displacement over it in
// the body frame of its start. The mean velocity over [t_a, t_b] becomes the
// IMU's velocity at t_b with the window's preintegration (Forster):
//   v_b = v̄_I + ½ g T + R_WI(t_a) (Δv − Δp / T),
//   v̄_I = R_WB(t_a) v̂ + (R_WB(t_b) − R_WB(t_a)) p_BI / T.
//
// Frames: W world, B body, I IMU, S LiDAR (core/frames.h); poses X_WB.
#pragma once

#include <deque>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/estimator/deskew.h"
#include "gauntlet/estimator/engine_selection.h"
#include "gauntlet/estimator/estimator.h"
#include "gauntlet/estimator/imu_preintegration.h"
#include "gauntlet/estimator/inertial_filter.h"
#include "gauntlet/estimator/lidar_observability.h"
#include "gauntlet/estimator/learned_inertial_engine.h"
#include "gauntlet/estimator/lidar_preprocess.h"
#include "gauntlet/estimator/scan_registration.h"
#include "gauntlet/estimator/visual_tracker.h"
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
  // Beyond this range a scan point is matched only to features that hold it in
  // the sensor's xy plane, not along its z: its map line must run within 26°
  // of the sensor's z axis (|d·z_S| ≥ kFarLineMinAlignment), its map plane's
  // normal within 11.5° of the sensor's xy plane (|n·z_S| ≤ kFarPlaneMaxTilt),
  // and it is never matched point to point. Far away a spinning LiDAR samples
  // a surface in horizontal strips, one per beam, with gaps of range × beam
  // spacing between them; where a gap exceeds a map voxel, the lines and
  // tilted planes fitted there are the strips' own, and they move with the
  // viewpoint (a beam hits a surface lower as the sensor approaches). Their
  // residuals then pull the pitch one way scan after scan, and the far points'
  // height turns that into a tilt the ground cannot undo (the ground holds the
  // pitch only against a map built at the tilted poses). Measured in
  // open_field (ugv, VLP-16, 2° between beams, 1 m map voxels): against a map
  // built at the true poses the far points bias the pitch by −1.6 mrad a scan;
  // from 25 m, about where one beam's strip fills a voxel (1 m / 0.035 rad =
  // 29 m), this rule takes that to +0.05 mrad, and the loop's ATE from 20 m to
  // 0.4 m. Off by default: indoors it also drops the far ceiling and floor,
  // which are real planes, and the office run loses accuracy
  // (docs/lidar-inertial-odometry.md). m; 0 off.
  double far_horizontal_range_m = 0.0;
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

  // Vision (Super Odometry's visual engine, visual_tracker.h): fused when
  // on and the scenario has a stereo camera (the named one, or the first).
  bool vision = false;
  VisualTrackerParams visual;
  // Adaptive engine selection (engine_selection.h) of the LiDAR and the
  // visual engine; off, both stay on whatever they contribute.
  bool engine_selection = false;
  EngineSelectionParams selection;
  // Re-acquisition after vision carried the pose without the LiDAR. Each
  // visual measurement holds its keyframe's pose as exact, so the state's
  // covariance does not grow with vision's drift and the returning LiDAR
  // could not pull the estimate back onto its map. While the LiDAR is not
  // applied and vision is, the pose covariance is widened by σ_p = this
  // fraction of the distance vision carried and σ_r = the rotation per
  // metre below (InertialFilter::SetPoseInflation); 0 disables it.
  double reacquire_drift_fraction = 0.0;
  double reacquire_rotation_rad_per_m = 0.0;
  // The learned inertial engine (super_odometry only).
  bool learned_inertial = false;
  LearnedEngineParams learned;
  // A window whose exteroceptive coverage is at least this on every
  // translation axis labels the online adaptation.
  double learned_label_coverage = 0.99;
};

// The three estimator types built on this class.
enum class LioVariant {
  kSuperOdometry,      // every adaptation, vision and engine selection (each a switch)
  kNoAdaptation,       // LiDAR and IMU, every adaptation off
  kFixedWeightFusion,  // the same engines as super_odometry, fixed weights: no direction split, no selection
};

// The parameters a variant accepts: super_odometry has the four adaptation
// switches and those of vision and engine selection; lio_no_adaptation
// none (every adaptation off); fixed_weight_fusion the visual parameters.
std::vector<ParamSpec> LioParamSpecs(LioVariant variant);

// The parameters from a validated map (ParamSpecs' defaults filled in).
// Throws InputError naming the parameter when a combination is invalid.
LioParams LioParamsFrom(const ParamMap& params, LioVariant variant);

class LidarInertialOdometry final : public Estimator {
 public:
  // Throws InputError if the context has no LiDAR, or not the named one, or
  // a parameter fails its Validate().
  LidarInertialOdometry(std::string name, const LioParams& params, const EstimatorContext& context);
  ~LidarInertialOdometry() override;

  std::string_view name() const override { return name_; }
  void AddImu(const ImuSample& sample) override;
  void AddLidar(const LidarScan& scan) override;
  void AddImage(const CameraFrame& frame) override;
  StateEstimate Estimate() const override;
  const DiagnosticsTable* UpdateDiagnostics() const override { return &diagnostics_; }
  const DiagnosticsTable* UpdateTiming() const override { return &timing_; }
  const std::vector<EngineEvent>* EngineEvents() const override {
    return params_.engine_selection ? &events_ : nullptr;
  }

 private:
  // Starts the sweep poses again at the filter's restart.
  void RestartSweep();
  // Moves the sweep poses by a correction of the filter's pose (world
  // frame, left), after an update that did not come from a scan.
  void ShiftSweep(const Pose& correction);
  // Correspondences of the downsampled scan at a body pose hypothesis;
  // `planes` (optional) receives the point-to-plane ones for the
  // observability analysis.
  Correspondences Associate(const Pose& X_WB, double radius_m,
                            std::vector<PlaneCorrespondence>* planes) const;
  // The learned engine at an IMU sample: feeds it, and at a window's end
  // labels it, blends its velocity into the state and switches its event.
  void RunLearned(const ImuSample& sample);
  // Each source's coverage of the body translation axes over [t_a, t_b]
  // (header): spans of (t0, t1] with the per-axis coverage.
  struct CoverageSpan {
    Timestamp t0 = 0, t1 = 0;
    Eigen::Vector3d e = Eigen::Vector3d::Zero();
  };
  static Eigen::Vector3d Coverage(const std::deque<CoverageSpan>& spans, Timestamp t_a, Timestamp t_b);
  static void AddSpan(std::deque<CoverageSpan>& spans, Timestamp t, Timestamp period, const Eigen::Vector3d& e);

  std::string name_;
  LioParams params_;
  EstimatorContext context_;
  LidarCalibration lidar_;

  InertialFilter inertial_;
  // X_WS at each IMU sample since the last restart of the propagation (for
  // deskew), and the filter's restart count they follow.
  std::deque<StampedPose> sweep_poses_;
  int sweep_resets_ = -1;

  // Vision and the engine switches; per-scan sums of the frames since the
  // previous scan for the diagnostics.
  std::unique_ptr<VisualTracker> tracker_;
  EngineSwitch lidar_switch_;
  EngineSwitch vision_switch_;
  std::vector<EngineEvent> events_;
  Vector6d vision_information_ = Vector6d::Zero();  // diagonal, summed over the frames
  int vision_frames_ = 0;
  int vision_applied_ = 0;
  // Time of the last camera frame the tracker measured (none before it): a
  // scan period without a frame is no sample for vision's switch while the
  // next frame is still due (a camera slower than the LiDAR).
  std::optional<Timestamp> last_vision_frame_t_;
  // Distance driven since the LiDAR was last applied over scan periods in
  // which vision was (re-acquisition), m; the position at the last scan
  // (none before the first).
  double vision_carried_m_ = 0.0;
  std::optional<Eigen::Vector3d> last_scan_position_;
  int vision_inliers_ = 0;

  // The learned engine, its window's preintegration (biases at the window's
  // start), the exteroceptive coverage and the latest window's blend.
  std::unique_ptr<LearnedInertialEngine> learned_;
  std::optional<ImuPreintegration> learned_window_;
  ImuSample learned_last_;
  std::deque<CoverageSpan> lidar_coverage_;
  std::deque<CoverageSpan> vision_coverage_;
  Eigen::Vector3d learned_weight_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d learned_v_B_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  Eigen::Vector3d learned_sigma_B_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double learned_loss_ = std::numeric_limits<double>::quiet_NaN();
  bool learned_on_ = false;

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
