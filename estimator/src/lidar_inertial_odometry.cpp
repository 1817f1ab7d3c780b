#include "gauntlet/estimator/lidar_inertial_odometry.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <numbers>
#include <utility>

#include <Eigen/Cholesky>

#include "gauntlet/core/axes.h"
#include "gauntlet/core/error.h"

namespace gauntlet::estimator {
namespace {

// Sweep poses older than this are dropped: a sweep lasts 0.05–0.1 s.
constexpr Timestamp kSweepHistory_ns = 500'000'000;
// A scan with fewer downsampled points than this is not registered (dense
// smoke, a blocked sensor): the inertial prediction carries on.
constexpr std::size_t kMinScanPoints = 30;
// Neighbours of a point-to-line or point-to-point correspondence.
constexpr int kNeighbours = 5;

// Status codes of the `registration` diagnostics column.
constexpr double kRegistrationSkipped = -1.0;

// Re-acquisition defaults of super_odometry: the visual engine drifts
// 0.7-2.8 % of the distance it carries in the bundled worlds (vio in the
// office, the dark corridor), and its yaw about 0.02° per metre (30 m in
// the office with the LiDAR covered); the bounds leave a margin.
constexpr double kReacquireDriftFraction = 0.03;
constexpr double kReacquireRotationDegPerM = 0.05;

// far_horizontal_range_m's bounds (LioParams): a far point's map line must
// run within acos(0.9) = 26° of the sensor's z axis, its plane's normal
// within asin(0.2) = 11.5° of the sensor's xy plane. A beam's strip fits a
// line in the scan plane (|d·z_S| ≈ 0), far from the first bound; the
// second keeps the upright walls, trunks and rocks' sides that hold x, y
// and yaw in open terrain, and drops the tilted and level fits of strips
// (a strip across an upright surface fits a level plane as well).
constexpr double kFarLineMinAlignment = 0.9;
constexpr double kFarPlaneMaxTilt = 0.2;

// Coverage spans older than this are dropped: a learned window lasts 1 s.
constexpr Timestamp kLearnedCoverageHistory_ns = 3'000'000'000;

double Seconds(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double>(b - a).count();
}

double Num(const ParamMap& m, const char* key) { return std::get<double>(m.at(key)); }
int Int(const ParamMap& m, const char* key) { return static_cast<int>(std::lround(Num(m, key))); }

const double kNaN = std::numeric_limits<double>::quiet_NaN();

// One period of a sensor's rate, ns (a tenth of a second when unknown).
Timestamp PeriodNs(double rate_hz) {
  return rate_hz > 0.0 ? static_cast<Timestamp>(std::llround(1e9 / rate_hz)) : 100'000'000;
}

}  // namespace

std::vector<ParamSpec> LioParamSpecs(LioVariant variant) {
  const LioParams d;
  std::vector<ParamSpec> specs = {
      {"lidar", std::string(), 0, 0, "name of the LiDAR to use; empty takes the first"},
      {"weak_confidence_threshold", d.observability.weak_confidence_threshold, 0.0, 1.0,
       "an axis whose confidence gamma is below this is flagged weak"},
      {"weak_max_condition", d.observability.max_condition, 0.0, 1e12,
       "an axis with low confidence is flagged only where the scan's Gelfand matrix has a direction along it "
       "more than this factor weaker than the strongest; 0: confidence alone"},
      {"direction_vote", std::string("soft"), 0, 0,
       "how correspondences vote for axes: soft (each splits its vote by its information per axis), "
       "per_group (largest translation and largest rotation entry) or six_way (one label among all "
       "six, the paper as written)",
       {std::string(ToString(LabelVote::kSoft)), std::string(ToString(LabelVote::kPerGroup)),
        std::string(ToString(LabelVote::kSixWay))}},
      {"moment_scale_m", d.observability.moment_scale_m, 0.01, 100.0,
       "length L making a moment p x n commensurable with a normal in Obs_i without adaptive scale, m"},
      {"obscurant_max_range_m", d.obscurants.max_range_m, 0.1, 100.0,
       "obscurant filter: returns farther than this are never obscurants, m"},
      {"obscurant_max_intensity_range2", d.obscurants.max_intensity_range2, 0.0, 1e6,
       "obscurant filter: a return with intensity x range^2 below this is an obscurant"},
      {"scan_voxel_m", d.scan_voxel_m, 0.05, 5.0, "scan downsampling voxel without adaptive scale, m"},
      {"neighbour_radius_m", d.neighbour_radius_m, 0.1, 6.0,
       "radius of the line and point neighbourhoods without adaptive scale, m"},
      {"edge_curvature", d.edge_curvature, 0.0, 1.0,
       "points whose scan-line curvature exceeds this are edges, matched to map lines"},
      {"edge_noise_factor", d.edge_noise_factor, 0.0, 100.0,
       "an edge point also lies this many range-noise sigmas off its ring neighbours' centroid"},
      {"max_correspondence_m", d.max_correspondence_m, 0.01, 10.0,
       "correspondences farther than this from their map feature are dropped, m"},
      {"far_horizontal_range_m", d.far_horizontal_range_m, 0.0, 1000.0,
       "beyond this range a point is matched only to map lines near the sensor's z axis and to planes whose "
       "normal lies near its xy plane (a sparse LiDAR's far beam strips are not structure), m; 0 off"},
      {"map_voxel_m", d.map.voxel_size_m, 0.1, 10.0, "edge of a map voxel (one plane each), m"},
      {"map_points_per_voxel", static_cast<double>(d.map.max_points_per_voxel), 5.0, 1000.0,
       "points a map voxel keeps", {}, true},
      {"map_min_planarity", d.map.min_planarity, 0.0, 1.0,
       "a map voxel's plane is matched only if its planarity (s2 - s3)/s1 is at least this"},
      {"map_max_range_m", d.map.max_range_m, 10.0, 1000.0, "map voxels farther than this are dropped, m"},
      {"map_max_age_s", d.map.max_age_s, 0.1, 1e6, "map voxels unseen for this long are dropped, s"},
      {"map_max_voxels", static_cast<double>(d.map.max_voxels), 1.0, 1e8, "cap on the map's voxel count", {}, true},
      {"lidar_sigma_m", d.registration.lidar_sigma_m, 1e-4, 1.0,
       "standard deviation of a point-to-plane residual of weight 1, m"},
      {"loss_scale_m", d.registration.loss_scale_m, 1e-3, 10.0, "scale of the Cauchy loss, m"},
      {"max_outer_iterations", static_cast<double>(d.registration.max_outer_iterations), 1.0, 50.0,
       "re-associations per scan", {}, true},
      {"max_solver_iterations", static_cast<double>(d.registration.max_solver_iterations), 1.0, 100.0,
       "solver iterations per association", {}, true},
      {"outer_step_tolerance", d.registration.outer_step_tolerance, 0.0, 1.0,
       "re-association stops once a solve moves the pose by less than this (m and rad together)"},
      {"static_init_s", d.static_init_s, 0.0, 10.0,
       "IMU data at rest at the start used to initialise the biases, s; 0 disables"},
  };
  const LioParams defaults;
  if (variant == LioVariant::kSuperOdometry) {
    const std::vector<ParamSpec> switches = {
        {"adaptive_feature_selection", true, 0, 0,
         "weight LiDAR residuals by the PCA shape of their neighbourhood and visual tracks by their "
         "tracking-Hessian covariance, keeping the informative ones"},
        {"adaptive_state_direction", true, 0, 0,
         "weak axes take LiDAR information scaled by gamma and the prior's (inertial and visual) by 1 - gamma"},
        {"obscurant_filter", true, 0, 0, "drop returns from smoke, fog and dust before registration"},
        {"adaptive_scale", true, 0, 0, "scan voxel and neighbour radius follow the scale of the scene"},
        {"vision", true, 0, 0, "fuse the stereo visual odometry when the scenario has a stereo camera"},
        {"engine_selection", true, 0, 0,
         "switch an engine off when its contribution stays low, and on when it recovers"},
        {"engine_min_contribution", defaults.selection.min_contribution, 0.001, 0.999,
         "an engine contributing less than this share of the information on every axis is low"},
        {"engine_off_window_s", defaults.selection.off_window_s, 0.1, 60.0,
         "an engine low for this long is switched off, s"},
        {"engine_on_window_s", defaults.selection.on_window_s, 0.1, 60.0,
         "an engine off whose would-be contribution stays above the threshold this long is switched on, s"},
        {"reacquire_drift_fraction", kReacquireDriftFraction, 0.0, 1.0,
         "while vision carries the pose without the LiDAR, its position sigma grows by this fraction of the "
         "distance driven, so the returning LiDAR can pull it back onto the map; 0 disables"},
        {"reacquire_rotation_deg_per_m", kReacquireRotationDegPerM, 0.0, 10.0,
         "the same for the attitude sigma, degrees per metre driven"},
        {"learned_inertial", true, 0, 0,
         "the learned inertial engine: its velocity enters where the LiDAR and vision leave an axis uncovered "
         "(needs a 200 Hz IMU)"},
        {"learned_model", defaults.learned.model, 0, 0,
         "weights of the inertial network (gauntlet train-imu); relative paths from the source root"},
        {"learned_head", std::string(""), 0, 0, "network head; empty: the robot's platform"},
        {"learned_adapt", true, 0, 0,
         "adapt LoRA adapters on line from the fusion's poses while the LiDAR or vision covers every axis"},
        {"learned_learning_rate", defaults.learned.learning_rate, 1e-6, 1.0, "the online adaptation's Adam rate"},
        {"learned_lora_rank", static_cast<double>(defaults.learned.lora_rank), 1.0, 64.0,
         "rank of the LoRA adapters", {}, true},
        {"learned_batch", static_cast<double>(defaults.learned.batch), 1.0, 256.0,
         "labelled windows per adaptation step (one step per 1 s window)", {}, true},
        {"learned_min_windows", static_cast<double>(defaults.learned.min_windows), 1.0, 1e6,
         "labelled windows before the first adaptation step", {}, true},
        {"learned_label_coverage", defaults.learned_label_coverage, 0.0, 1.0,
         "a window the exteroceptive engines cover at least this much on every axis labels the adaptation"},
    };
    specs.insert(specs.begin() + 1, switches.begin(), switches.end());
  }
  if (variant != LioVariant::kNoAdaptation) {
    for (const ParamSpec& spec : VisualTrackerParamSpecs()) specs.push_back(spec);
  }
  return specs;
}

LioParams LioParamsFrom(const ParamMap& m, LioVariant variant) {
  LioParams p;
  p.lidar = std::get<std::string>(m.at("lidar"));
  const auto flag = [&](const char* key) { return std::get<bool>(m.at(key)); };
  switch (variant) {
    case LioVariant::kSuperOdometry:
      p.adaptive_feature_selection = flag("adaptive_feature_selection");
      p.adaptive_state_direction = flag("adaptive_state_direction");
      p.obscurant_filter = flag("obscurant_filter");
      p.adaptive_scale = flag("adaptive_scale");
      p.vision = flag("vision");
      p.engine_selection = flag("engine_selection");
      p.selection.min_contribution = Num(m, "engine_min_contribution");
      p.selection.off_window_s = Num(m, "engine_off_window_s");
      p.selection.on_window_s = Num(m, "engine_on_window_s");
      p.reacquire_drift_fraction = Num(m, "reacquire_drift_fraction");
      p.reacquire_rotation_rad_per_m = Num(m, "reacquire_rotation_deg_per_m") * std::numbers::pi / 180.0;
      p.learned_inertial = flag("learned_inertial");
      p.learned.model = std::get<std::string>(m.at("learned_model"));
      p.learned.head = std::get<std::string>(m.at("learned_head"));
      p.learned.adapt = flag("learned_adapt");
      p.learned.learning_rate = Num(m, "learned_learning_rate");
      p.learned.lora_rank = Int(m, "learned_lora_rank");
      p.learned.batch = Int(m, "learned_batch");
      p.learned.min_windows = Int(m, "learned_min_windows");
      p.learned.capacity = std::max(p.learned.capacity, p.learned.batch);
      p.learned_label_coverage = Num(m, "learned_label_coverage");
      break;
    case LioVariant::kNoAdaptation:
      p.adaptive_feature_selection = p.adaptive_state_direction = p.obscurant_filter = p.adaptive_scale = false;
      p.vision = p.engine_selection = false;
      break;
    case LioVariant::kFixedWeightFusion:
      // The same engines, their own front-end adaptations included; fixed
      // weights: no direction split, no selection.
      p.adaptive_feature_selection = p.obscurant_filter = p.adaptive_scale = true;
      p.adaptive_state_direction = false;
      p.vision = true;
      p.engine_selection = false;
      break;
  }
  if (variant != LioVariant::kNoAdaptation) {
    p.visual = VisualTrackerParamsFrom(m);
    p.visual.visual.adaptive_feature_selection = p.adaptive_feature_selection;
  }
  p.observability.weak_confidence_threshold = Num(m, "weak_confidence_threshold");
  p.observability.max_condition = Num(m, "weak_max_condition");
  p.observability.moment_scale_m = Num(m, "moment_scale_m");
  const std::string vote = std::get<std::string>(m.at("direction_vote"));
  if (vote == ToString(LabelVote::kSoft)) {
    p.observability.vote = LabelVote::kSoft;
  } else if (vote == ToString(LabelVote::kPerGroup)) {
    p.observability.vote = LabelVote::kPerGroup;
  } else if (vote == ToString(LabelVote::kSixWay)) {
    p.observability.vote = LabelVote::kSixWay;
  } else {
    throw InputError("direction_vote = " + vote + ": must be soft, per_group or six_way");
  }
  p.obscurants.max_range_m = Num(m, "obscurant_max_range_m");
  p.obscurants.max_intensity_range2 = Num(m, "obscurant_max_intensity_range2");
  p.scan_voxel_m = Num(m, "scan_voxel_m");
  p.neighbour_radius_m = Num(m, "neighbour_radius_m");
  p.max_correspondence_m = Num(m, "max_correspondence_m");
  p.far_horizontal_range_m = Num(m, "far_horizontal_range_m");
  p.edge_curvature = Num(m, "edge_curvature");
  p.edge_noise_factor = Num(m, "edge_noise_factor");
  p.map.voxel_size_m = Num(m, "map_voxel_m");
  p.map.max_points_per_voxel = Int(m, "map_points_per_voxel");
  p.map.min_planarity = Num(m, "map_min_planarity");
  p.map.max_range_m = Num(m, "map_max_range_m");
  p.map.max_age_s = Num(m, "map_max_age_s");
  p.map.max_voxels = static_cast<std::int64_t>(std::llround(Num(m, "map_max_voxels")));
  p.map.neighbour_radius_m = std::min(p.neighbour_radius_m, 3.0 * p.map.voxel_size_m);
  p.registration.lidar_sigma_m = Num(m, "lidar_sigma_m");
  p.registration.loss_scale_m = Num(m, "loss_scale_m");
  p.registration.max_outer_iterations = Int(m, "max_outer_iterations");
  p.registration.max_solver_iterations = Int(m, "max_solver_iterations");
  p.registration.outer_step_tolerance = Num(m, "outer_step_tolerance");
  p.static_init_s = Num(m, "static_init_s");
  return p;
}

namespace {

std::vector<std::string> DiagnosticColumns() {
  std::vector<std::string> c = ObservabilityDiagnostics::ColumnNames();
  for (std::string_view axis : kAxisNames) c.push_back("direction_prior_" + std::string(axis));
  for (const char* name :
       {"num_plane", "num_line", "num_point", "points_in", "points_out_of_range", "points_obscurant",
        "obscurant_fraction", "points_downsampled", "edge_points", "median_range_m", "scan_voxel_m",
        "neighbour_radius_m", "moment_scale_m", "map_voxels", "edge_map_voxels", "registration", "outer_iterations", "solver_iterations",
        "final_cost", "correction_m", "correction_rad", "deskew_outside", "bias_gyro_x", "bias_gyro_y",
        "bias_gyro_z", "bias_accel_x", "bias_accel_y", "bias_accel_z", "lidar_on", "vision_on", "vision_frames",
        "vision_applied", "vision_inliers", "reacquire_distance_m", "learned_on", "learned_adaptation_steps",
        "learned_loss", "learned_v_x", "learned_v_y", "learned_v_z", "learned_sigma_x", "learned_sigma_y",
        "learned_sigma_z"}) {
    c.push_back(name);
  }
  // Each engine's share of the posterior information per axis (vision: the
  // mean over its frames since the previous scan).
  for (std::string_view axis : kAxisNames) c.push_back("lidar_weight_" + std::string(axis));
  for (std::string_view axis : kAxisNames) c.push_back("vision_weight_" + std::string(axis));
  // The learned engine's blend β per axis at its latest window (0 on the
  // rotation axes, which it does not measure).
  for (std::string_view axis : kAxisNames) c.push_back("learned_imu_weight_" + std::string(axis));
  return c;
}

std::vector<std::string> TimingColumns() {
  return {"preprocess_s", "deskew_s", "downsample_s", "observability_s", "registration_s", "map_update_s",
          "total_s"};
}

}  // namespace

LidarInertialOdometry::LidarInertialOdometry(std::string name, const LioParams& params,
                                             const EstimatorContext& context)
    : name_(std::move(name)), params_(params), context_(context), inertial_(context, params.static_init_s),
      lidar_switch_("lidar", params.selection),
      vision_switch_("vision", params.selection),
      map_(params.map),
      edge_map_(params.map) {
  if (context_.lidars.empty()) {
    throw InputError("estimator " + name_ + ": needs a LiDAR; the scenario has none (sensors.lidar)");
  }
  if (params_.lidar.empty()) {
    lidar_ = context_.lidars.front();
  } else {
    const auto it = std::find_if(context_.lidars.begin(), context_.lidars.end(),
                                 [&](const LidarCalibration& l) { return l.name == params_.lidar; });
    if (it == context_.lidars.end()) {
      std::string valid;
      for (const auto& l : context_.lidars) valid += (valid.empty() ? "" : ", ") + l.name;
      throw InputError("estimator " + name_ + ": lidar = " + params_.lidar +
                       ": no such LiDAR in the scenario; valid: " + valid);
    }
    lidar_ = *it;
  }
  const std::string path = "estimators." + name_ + ".params";
  params_.observability.Validate({}, path);
  params_.obscurants.Validate({}, path);
  params_.registration.Validate({}, path);
  params_.selection.Validate(path);
  // Vision with the named stereo camera, or the first one when there is one.
  const bool has_stereo = std::any_of(context_.cameras.begin(), context_.cameras.end(),
                                      [](const CameraCalibration& c) { return c.stereo(); });
  if (params_.vision && (has_stereo || !params_.visual.camera.empty())) {
    tracker_ = std::make_unique<VisualTracker>(name_, params_.visual, context_);
  }
  if (params_.learned_inertial) learned_ = std::make_unique<LearnedInertialEngine>(params_.learned, context_, path);
  diagnostics_.columns = DiagnosticColumns();
  timing_.columns = TimingColumns();
  // The maps live in the start frame: the start position, z up, x along the
  // start heading. Their voxel grid then follows the robot, not the world's
  // axes, so what the estimator sees does not depend on where the world is
  // placed (a grid at 45° to a corridor cuts its walls differently).
  const double yaw0 = RollPitchYaw(context_.X_WB0.linear()).z();
  X_WO_ = MakePose(RotZ(yaw0), context_.X_WB0.translation());
  X_OW_ = X_WO_.inverse();
}

LidarInertialOdometry::~LidarInertialOdometry() = default;

void LidarInertialOdometry::RestartSweep() {
  sweep_resets_ = inertial_.resets();
  sweep_poses_.clear();
  sweep_poses_.push_back({inertial_.time(), inertial_.PredictedPose() * lidar_.X_BS});
}

void LidarInertialOdometry::ShiftSweep(const Pose& correction) {
  for (StampedPose& p : sweep_poses_) p.X_WS = correction * p.X_WS;
  sweep_resets_ = inertial_.resets();
  sweep_poses_.push_back({inertial_.time(), inertial_.PredictedPose() * lidar_.X_BS});
}

void LidarInertialOdometry::AddImage(const CameraFrame& frame) {
  if (!tracker_) return;
  std::optional<VisualUpdate> u = tracker_->AddImage(frame, inertial_);
  if (!u) return;
  if (u->measured && !u->rejected) vision_information_ += u->information.diagonal().cwiseMax(0.0);
  ++vision_frames_;
  last_vision_frame_t_ = frame.t;
  vision_inliers_ = u->engine.inliers;
  if (vision_switch_.on()) {
    const Pose X_pred = inertial_.PredictedPose();
    tracker_->Apply(*u, inertial_);
    if (u->applied) {
      ++vision_applied_;
      if (learned_) AddSpan(vision_coverage_, inertial_.time(), PeriodNs(tracker_->camera().rate_hz), Eigen::Vector3d::Ones());
      // The sweep so far moves with the correction (a reset would lose
      // the poses of its earlier rays).
      if (!sweep_poses_.empty() && sweep_poses_.back().t == inertial_.time()) sweep_poses_.pop_back();
      ShiftSweep(inertial_.PredictedPose() * X_pred.inverse());
    }
  }
  tracker_->Finish(*u, inertial_);
}

void LidarInertialOdometry::AddImu(const ImuSample& sample) {
  if (!inertial_.AddImu(sample)) return;
  if (tracker_) tracker_->FollowImu(inertial_);
  if (inertial_.resets() != sweep_resets_) {
    RestartSweep();
    return;
  }
  sweep_poses_.push_back({sample.t, inertial_.PredictedPose() * lidar_.X_BS});
  while (sweep_poses_.size() > 2 && sweep_poses_.front().t < sample.t - kSweepHistory_ns) {
    sweep_poses_.pop_front();
  }
  if (learned_) RunLearned(sample);
}

void LidarInertialOdometry::AddSpan(std::deque<CoverageSpan>& spans, Timestamp t, Timestamp period,
                                    const Eigen::Vector3d& e) {
  // A span runs from the previous one's end, or one sensor period back
  // when it is the first or follows a gap.
  const bool follows = !spans.empty() && t - spans.back().t1 <= 2 * period;
  const Timestamp t0 = follows ? spans.back().t1 : t - period;
  if (t0 >= t) return;
  spans.push_back({t0, t, e});
  while (spans.size() > 2 && spans.front().t1 < t - kLearnedCoverageHistory_ns) spans.pop_front();
}

Eigen::Vector3d LidarInertialOdometry::Coverage(const std::deque<CoverageSpan>& spans, Timestamp t_a,
                                                Timestamp t_b) {
  if (spans.empty() || t_b <= t_a) return Eigen::Vector3d::Zero();
  // Time after the last span counts as covered when the next is simply not
  // in yet (within 1.5 periods), and as uncovered once the source has
  // stopped; time before the first span is uncovered.
  const CoverageSpan& last = spans.back();
  const Timestamp period = std::max<Timestamp>(1, last.t1 - last.t0);
  const Timestamp end = t_b - last.t1 <= period + period / 2 ? std::min(t_b, last.t1) : t_b;
  if (end <= t_a) return Eigen::Vector3d::Zero();
  Eigen::Vector3d covered = Eigen::Vector3d::Zero();
  for (const CoverageSpan& s : spans) {
    const Timestamp overlap = std::min(s.t1, end) - std::max(s.t0, t_a);
    if (overlap > 0) covered += s.e * static_cast<double>(overlap);
  }
  return (covered / static_cast<double>(end - t_a)).cwiseMin(1.0).cwiseMax(0.0);
}

void LidarInertialOdometry::RunLearned(const ImuSample& sample) {
  const Pose X_WB = inertial_.PredictedPose();
  if (learned_window_) learned_window_->Integrate(learned_last_, sample);
  learned_last_ = sample;
  const std::optional<LearnedWindow> w =
      learned_->Add(sample, X_WB, inertial_.bias_gyro(), inertial_.bias_accel());
  if (!w) {
    if (!learned_window_) learned_window_.emplace(inertial_.bias_gyro(), inertial_.bias_accel(), inertial_.noise());
    return;
  }
  // The window's preintegration is complete; the next starts here.
  const ImuPreintegration window = *learned_window_;
  learned_window_.emplace(inertial_.bias_gyro(), inertial_.bias_accel(), inertial_.noise());
  if (!inertial_.initialised()) return;

  const Eigen::Vector3d e =
      Coverage(lidar_coverage_, w->t_a, w->t_b).cwiseMax(Coverage(vision_coverage_, w->t_a, w->t_b));
  const double T = ToSeconds(w->t_b - w->t_a);
  const Eigen::Matrix3d R_WB_a = w->X_WB_a.linear();
  learned_v_B_ = w->v_B;
  learned_sigma_B_ = w->variance_B.cwiseSqrt();
  // Adaptation: a window the exteroceptive engines covered labels itself
  // with the fusion's displacement over it.
  if (e.minCoeff() >= params_.learned_label_coverage) {
    const Eigen::Vector3d label = R_WB_a.transpose() * (X_WB.translation() - w->X_WB_a.translation()) / T;
    if (const std::optional<double> loss = learned_->Label(label)) learned_loss_ = *loss;
  }
  // The blend, per body axis.
  learned_weight_ = (Eigen::Vector3d::Ones() - e).cwiseMax(0.0);
  const bool on = learned_weight_.maxCoeff() >= 0.5;
  if (params_.engine_selection && on != learned_on_) {
    std::string axes;
    for (int i = 0; i < 3; ++i) {
      if (learned_weight_(i) >= 0.5) axes += (axes.empty() ? "" : ", ") + std::string(kAxisNames[static_cast<std::size_t>(i)]);
    }
    events_.push_back({w->t_b, "learned_imu", on,
                       on ? "the LiDAR and vision covered axis " + axes + " under half of the last 1 s window"
                          : "the LiDAR or vision covered every axis over half of the last 1 s window"});
  }
  learned_on_ = on;
  if (learned_weight_.maxCoeff() <= 0.0) return;

  // The mean body velocity as the IMU's velocity now (header).
  const Eigen::Vector3d p_BI = context_.X_BI.translation();
  const Eigen::Matrix3d R_WI_a = R_WB_a * context_.X_BI.linear();
  const PreintegratedDelta d = window.Corrected(inertial_.bias_gyro(), inertial_.bias_accel());
  const Eigen::Vector3d v_mean_I = R_WB_a * w->v_B + (X_WB.linear() - R_WB_a) * p_BI / T;
  const Eigen::Vector3d v_b = v_mean_I + 0.5 * GravityW() * T + R_WI_a * (d.dv - d.dp / T);
  Eigen::Vector3d weight_per_variance;
  for (int i = 0; i < 3; ++i) weight_per_variance(i) = learned_weight_(i) / std::max(w->variance_B(i), 1e-8);
  const Eigen::Matrix3d information = R_WB_a * weight_per_variance.asDiagonal() * R_WB_a.transpose();
  const Pose X_pred = inertial_.PredictedPose();
  inertial_.ConditionOnVelocity(v_b, information);
  if (!sweep_poses_.empty() && sweep_poses_.back().t == inertial_.time()) sweep_poses_.pop_back();
  const Pose correction = inertial_.PredictedPose() * X_pred.inverse();
  ShiftSweep(correction);
  if (tracker_) tracker_->Shift(inertial_, correction);
}

Correspondences LidarInertialOdometry::Associate(const Pose& X_WB, double radius_m,
                                                 std::vector<PlaneCorrespondence>* planes) const {
  Correspondences out;
  out.planes.reserve(scan_S_.size());
  // Queries in the maps' frame O; correspondences back in W for the solve.
  const Pose X_OS = X_OW_ * X_WB * lidar_.X_BS;
  const Eigen::Matrix3d R_WO = X_WO_.linear();
  const Eigen::Matrix3d R_BS = lidar_.X_BS.linear();
  const Eigen::Matrix3d R_BW = X_WB.linear().transpose();
  const bool afs = params_.adaptive_feature_selection;
  const double gate = params_.max_correspondence_m;
  // Beyond far_horizontal_range_m only features that hold a point in the
  // sensor's xy plane (LioParams): lines along the sensor's z, planes whose
  // normal lies near its xy plane, no point-to-point.
  const double far_m = params_.far_horizontal_range_m;
  const Eigen::Vector3d z_S_O = X_OS.linear().col(2);
  const auto far = [&](const Eigen::Vector3d& p_S) {
    return far_m > 0.0 && p_S.squaredNorm() > far_m * far_m;
  };
  const auto plane_allowed = [&](const Eigen::Vector3d& p_S, const Eigen::Vector3d& n_O) {
    return !far(p_S) || std::abs(n_O.dot(z_S_O)) <= kFarPlaneMaxTilt;
  };
  const auto add_plane = [&](const Eigen::Vector3d& p_S, const Eigen::Vector3d& q_O,
                             const Eigen::Vector3d& n_O, const FeatureWeights& shape) {
    const Eigen::Vector3d n_W = R_WO * n_O;
    out.planes.push_back({p_S, X_WO_ * q_O, n_W, afs ? 2.0 * shape.w_plane : 1.0});
    if (planes != nullptr) planes->push_back({R_BS * p_S, R_BW * n_W, shape.planarity});
  };
  // A point against the PCA shape of its nearest map neighbours: the
  // dominant shape, each weight over its largest value. `lines` is false
  // for surface points: a line-like neighbourhood of a surface point is a
  // ring's arc, not structure, and is not matched.
  const auto match_neighbours = [&](const Eigen::Vector3d& p_S, const Eigen::Vector3d& q_O,
                                    const VoxelMap& map, bool lines) {
    const std::vector<Eigen::Vector3d> nn = map.KNearest(q_O, kNeighbours, radius_m);
    if (nn.size() < 3) return;
    const FeatureWeights shape = PcaWeights(nn);
    if (!shape.ok()) return;
    const double line = shape.w_line, plane = 2.0 * shape.w_plane, point = 3.0 * shape.w_point;
    if (line > plane && line > point) {
      if (!lines) return;
      const Eigen::Vector3d d = shape.line_direction;
      if (far(p_S) && std::abs(d.dot(z_S_O)) < kFarLineMinAlignment) return;
      const Eigen::Vector3d e = q_O - shape.centroid;
      if ((e - d * d.dot(e)).norm() <= gate) {
        out.lines.push_back({p_S, X_WO_ * shape.centroid, R_WO * d, afs ? line : 1.0});
      }
    } else if (plane >= point) {
      if (!plane_allowed(p_S, shape.normal)) return;
      if (std::abs(shape.normal.dot(q_O - shape.centroid)) <= gate) add_plane(p_S, shape.centroid, shape.normal, shape);
    } else if (!far(p_S) && (q_O - nn.front()).norm() <= gate) {
      out.points.push_back({p_S, X_WO_ * nn.front(), afs ? point : 1.0});
    }
  };
  // Surface points: the voxel plane, else their neighbours in the surface map.
  for (const Eigen::Vector3d& p_S : scan_S_) {
    const Eigen::Vector3d q_O = X_OS * p_S;
    if (const auto m = map_.NearestPlane(q_O); m && std::abs(m->signed_distance_m) <= gate) {
      if (!plane_allowed(p_S, m->normal_W)) continue;
      add_plane(p_S, m->centroid_W, m->normal_W, m->shape);
      continue;
    }
    match_neighbours(p_S, q_O, map_, false);
  }
  // Edge points: their neighbours in the edge map.
  for (const Eigen::Vector3d& p_S : edges_S_) match_neighbours(p_S, X_OS * p_S, edge_map_, true);
  return out;
}

void LidarInertialOdometry::AddLidar(const LidarScan& scan) {
  if (!inertial_.started() || scan.sensor != lidar_.name) return;
  using Clock = std::chrono::steady_clock;
  const auto t0 = Clock::now();
  std::vector<double> row(diagnostics_.columns.size(), kNaN);
  const auto set = [&](const char* column, double value) {
    row[static_cast<std::size_t>(diagnostics_.Column(column))] = value;
  };

  // 1. Preprocess.
  std::vector<LidarPoint> points = scan.points;
  const PreprocessStats pre = PreprocessScan(points, lidar_.min_range_m, lidar_.max_range_m,
                                             params_.obscurant_filter ? &params_.obscurants : nullptr);
  set("points_in", pre.input);
  set("points_out_of_range", pre.out_of_range);
  set("points_obscurant", pre.obscurant);
  const int in_range = pre.input - pre.out_of_range;
  set("obscurant_fraction", in_range > 0 ? static_cast<double>(pre.obscurant) / in_range : 0.0);
  const auto t1 = Clock::now();

  // 2. Deskew into the sensor frame at the latest IMU time.
  const Timestamp t_ref = inertial_.time();
  const std::vector<StampedPose> poses(sweep_poses_.begin(), sweep_poses_.end());
  const DeskewResult deskew = Deskew(poses, scan.t_start, t_ref, points);
  set("deskew_outside", deskew.num_outside);
  const auto t2 = Clock::now();

  // 3. Scale and downsampling.
  const double median_range = MedianRange(points);
  ScaleChoice scale{params_.scan_voxel_m, params_.neighbour_radius_m, params_.observability.moment_scale_m};
  if (params_.adaptive_scale) scale = ChooseScale(median_range, params_.scale);
  set("median_range_m", median_range);
  set("scan_voxel_m", scale.scan_voxel_m);
  set("neighbour_radius_m", scale.neighbour_radius_m);
  set("moment_scale_m", scale.moment_scale_m);
  // Edges by scan-line curvature, then each class downsampled on its own.
  const ScanLineShape shape = ComputeScanLineShape(points);
  const double min_edge_offset = params_.edge_noise_factor * lidar_.range_noise_m;
  std::vector<Eigen::Vector3d> surfaces, edges;
  surfaces.reserve(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d p(points[i].x, points[i].y, points[i].z);
    (IsEdge(shape, i, params_.edge_curvature, min_edge_offset) ? edges : surfaces).push_back(p);
  }
  scan_S_ = VoxelDownsample(surfaces, scale.scan_voxel_m);
  edges_S_ = VoxelDownsample(edges, scale.scan_voxel_m);
  set("points_downsampled", static_cast<double>(scan_S_.size() + edges_S_.size()));
  set("edge_points", static_cast<double>(edges_S_.size()));
  const auto t3 = Clock::now();

  const Pose X_pred = inertial_.PredictedPose();
  // Re-acquisition: the distance vision has carried the pose since the
  // LiDAR was last applied widens the prior of this registration.
  if (vision_carried_m_ > 0.0) {
    inertial_.SetPoseInflation(params_.reacquire_drift_fraction * vision_carried_m_,
                               params_.reacquire_rotation_rad_per_m * vision_carried_m_);
  }
  auto t4 = t3, t5 = t3;
  Pose X_WB = X_pred;
  set("registration", kRegistrationSkipped);
  Vector6d lidar_information = Vector6d::Zero();
  bool lidar_applied = false;
  if (inertial_.initialised() && map_.num_voxels() > 0 && scan_S_.size() + edges_S_.size() >= kMinScanPoints) {
    // 4. Associate at the prediction; the adaptive state direction.
    std::vector<PlaneCorrespondence> planes;
    Correspondences first = Associate(X_pred, scale.neighbour_radius_m, &planes);
    ObservabilityParams observability = params_.observability;
    observability.moment_scale_m = scale.moment_scale_m;
    const ObservabilityDiagnostics obs = AnalyzeObservability(planes, observability);
    const std::vector<double> obs_values = obs.Values();
    std::copy(obs_values.begin(), obs_values.end(), row.begin());
    std::optional<InformationSplit> split;
    InformationSplit applied;
    applied.lidar.setOnes();
    bool any_weak = false;
    for (int i = 0; i < 6; ++i) {
      const bool take_prior = params_.adaptive_state_direction && obs.weak[static_cast<std::size_t>(i)];
      if (take_prior) {
        applied.lidar(i) = std::clamp(obs.gamma(i), 0.0, 1.0);
        applied.prior(i) = 1.0 - applied.lidar(i);
        any_weak = true;
      }
      row[static_cast<std::size_t>(diagnostics_.Column("direction_prior_" +
                                                       std::string(kAxisNames[static_cast<std::size_t>(i)])))] =
          take_prior ? 1.0 : 0.0;
    }
    if (any_weak) split = applied;
    t4 = Clock::now();

    // 5. The joint solve with the inertial prior.
    const InertialPosePrior prior = inertial_.PosePrior();
    ScanRegistrationInput input;
    input.X_WB_init = X_pred;
    input.X_BS = lidar_.X_BS;
    input.prior = PosePrior{X_pred, prior.information};
    input.split = split;
    bool first_call = true;
    const AssociateFn associate = [&](const Pose& X) {
      if (first_call) {
        first_call = false;
        return std::move(first);
      }
      return Associate(X, scale.neighbour_radius_m, nullptr);
    };
    const ScanRegistrationResult result = RegisterScan(input, associate, params_.registration);
    set("registration", static_cast<double>(result.status));
    set("num_plane", result.num_plane);
    set("num_line", result.num_line);
    set("num_point", result.num_point);
    set("outer_iterations", result.outer_iterations);
    set("solver_iterations", result.solver_iterations);
    set("final_cost", result.final_cost);
    t5 = Clock::now();

    // The LiDAR's information per axis: the solution's less the (scaled)
    // prior's.
    if (result.status == RegistrationStatus::kOk) {
      const Matrix6d prior_used = split ? ScaleInformation(prior.information, split->prior) : prior.information;
      lidar_information = (result.information - prior_used).diagonal().cwiseMax(0.0);
    }

    // 6. Condition the full state on the registered pose (unless the engine
    // selection has switched the LiDAR off).
    if (result.status == RegistrationStatus::kOk && lidar_switch_.on()) {
      const Vector6d delta = PoseMinus(result.X_WB, X_pred);
      set("correction_m", delta.head<3>().norm());
      set("correction_rad", delta.tail<3>().norm());
      inertial_.ConditionOnPose(result.X_WB, result.covariance);
      RestartSweep();
      if (tracker_) tracker_->Shift(inertial_, inertial_.PredictedPose() * X_pred.inverse());
      X_WB = result.X_WB;
      lidar_applied = true;
    }
  }
  if (!inertial_.initialised() || map_.num_voxels() == 0 || lidar_applied) {
    // 7. The map: the scan at its registered pose (or, before the first
    // registration, at the prediction).
    const Pose X_OS = X_OW_ * X_WB * lidar_.X_BS;
    std::vector<Eigen::Vector3d> p_O;
    p_O.reserve(scan_S_.size());
    for (const Eigen::Vector3d& p : scan_S_) p_O.push_back(X_OS * p);
    map_.Update(p_O, X_OS.translation(), t_ref);
    p_O.clear();
    for (const Eigen::Vector3d& p : edges_S_) p_O.push_back(X_OS * p);
    edge_map_.Update(p_O, X_OS.translation(), t_ref);
  }
  // The engines' weights per axis over this scan period: the LiDAR's
  // information at this scan against vision's over the frames since the
  // previous one (engine_selection.h), applied or not (an engine switched
  // off still measures what it would bring). Then the switches.
  const Vector6d lidar_contribution = Contribution(lidar_information, vision_information_);
  const Vector6d vision_contribution = Contribution(vision_information_, lidar_information);
  if (params_.engine_selection && inertial_.initialised() && map_.num_voxels() > 0) {
    if (auto event = lidar_switch_.Update(t_ref, lidar_contribution.maxCoeff())) events_.push_back(std::move(*event));
    // A scan period in which no frame arrived, while the camera's next
    // frame is still due (within 1.5 of its periods of the last one), is
    // no sample: a camera slower than the LiDAR leaves every other period
    // empty, and those zeros would restart the switch's on-window for ever.
    // A camera that stops delivering counts as contributing nothing.
    if (tracker_) {
      const bool frame_due = vision_frames_ == 0 && last_vision_frame_t_ &&
                             t_ref - *last_vision_frame_t_ < 3 * PeriodNs(tracker_->camera().rate_hz) / 2;
      if (!frame_due) {
        if (auto event = vision_switch_.Update(t_ref, vision_contribution.maxCoeff())) {
          events_.push_back(std::move(*event));
        }
      }
    }
  }
  set("lidar_on", lidar_switch_.on() ? 1.0 : 0.0);
  set("vision_on", tracker_ ? (vision_switch_.on() ? 1.0 : 0.0) : kNaN);
  set("vision_frames", vision_frames_);
  set("vision_applied", vision_applied_);
  set("vision_inliers", tracker_ ? vision_inliers_ : kNaN);
  for (int i = 0; i < 6; ++i) {
    const std::string axis(kAxisNames[static_cast<std::size_t>(i)]);
    row[static_cast<std::size_t>(diagnostics_.Column("lidar_weight_" + axis))] = lidar_contribution(i);
    row[static_cast<std::size_t>(diagnostics_.Column("vision_weight_" + axis))] =
        tracker_ ? vision_contribution(i) : kNaN;
  }
  // The re-acquisition distance: reset by a LiDAR update, grown over a scan
  // period that vision carried without one.
  const Eigen::Vector3d position = inertial_.PredictedPose().translation();
  if (lidar_applied) {
    vision_carried_m_ = 0.0;
  } else if (last_scan_position_ && vision_applied_ > 0 &&
             (params_.reacquire_drift_fraction > 0.0 || params_.reacquire_rotation_rad_per_m > 0.0)) {
    vision_carried_m_ += (position - *last_scan_position_).norm();
  }
  last_scan_position_ = position;
  inertial_.SetPoseInflation(0.0, 0.0);
  set("reacquire_distance_m", vision_carried_m_);
  if (learned_) {
    AddSpan(lidar_coverage_, t_ref, PeriodNs(lidar_.rate_hz),
            lidar_applied ? Eigen::Vector3d::Ones() : Eigen::Vector3d::Zero());
    set("learned_on", learned_on_ ? 1.0 : 0.0);
    set("learned_adaptation_steps", learned_->adaptation_steps());
    set("learned_loss", learned_loss_);
    for (int i = 0; i < 3; ++i) {
      row[static_cast<std::size_t>(diagnostics_.Column("learned_v_x") + i)] = learned_v_B_(i);
      row[static_cast<std::size_t>(diagnostics_.Column("learned_sigma_x") + i)] = learned_sigma_B_(i);
    }
  }
  for (int i = 0; i < 6; ++i) {
    row[static_cast<std::size_t>(diagnostics_.Column("learned_imu_weight_" +
                                                     std::string(kAxisNames[static_cast<std::size_t>(i)])))] =
        !learned_ ? kNaN : i < 3 ? learned_weight_(i) : 0.0;
  }
  vision_information_.setZero();
  vision_frames_ = vision_applied_ = 0;
  set("map_voxels", static_cast<double>(map_.num_voxels()));
  set("edge_map_voxels", static_cast<double>(edge_map_.num_voxels()));
  for (int i = 0; i < 3; ++i) {
    row[static_cast<std::size_t>(diagnostics_.Column("bias_gyro_x") + i)] = inertial_.bias_gyro()(i);
    row[static_cast<std::size_t>(diagnostics_.Column("bias_accel_x") + i)] = inertial_.bias_accel()(i);
  }
  const auto t6 = Clock::now();
  diagnostics_.Add(t_ref, std::move(row));
  timing_.Add(t_ref, {Seconds(t0, t1), Seconds(t1, t2), Seconds(t2, t3), Seconds(t3, t4), Seconds(t4, t5),
                      Seconds(t5, t6), Seconds(t0, t6)});
}

StateEstimate LidarInertialOdometry::Estimate() const { return inertial_.Estimate(); }

}  // namespace gauntlet::estimator
