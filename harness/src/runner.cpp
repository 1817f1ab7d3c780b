#include "gauntlet/harness/runner.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <charconv>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <limits>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <sstream>
#include <thread>
#include <tuple>

#include <nlohmann/json.hpp>

#include "gauntlet/core/error.h"
#include "gauntlet/core/log.h"
#include "gauntlet/estimator/estimator.h"
#include "gauntlet/eval/allan.h"
#include "gauntlet/eval/assertion_eval.h"
#include "gauntlet/eval/metrics.h"
#include "gauntlet/harness/scenario_loader.h"
#include "gauntlet/reports/html_report.h"
#include "gauntlet/reports/imu_csv.h"
#include "parallel.h"
#include "gauntlet/reports/junit.h"
#include "gauntlet/reports/pcd.h"
#include "gauntlet/reports/png.h"
#include "gauntlet/reports/report_json.h"
#include "gauntlet/reports/text_file.h"
#include "gauntlet/eval/diagnostics_metrics.h"
#include "gauntlet/eval/engine_metrics.h"
#include "gauntlet/harness/alignment_reference.h"
#include "gauntlet/reports/diagnostics_csv.h"
#include "gauntlet/reports/tum.h"
#include "gauntlet/sensors/imu_model.h"
#include "gauntlet/sensors/lidar.h"
#include "gauntlet/sim/simulation.h"
#include "gauntlet/sim/world_info.h"
#include "camera_rig.h"
#include "degradations.h"

namespace gauntlet::harness {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// The counts of one LiDAR scan (for the sensor metrics).
struct LidarScanRecord {
  std::size_t lidar = 0;  // index in scenario.sensors.lidars
  Timestamp t_start = 0;
  sensors::LidarScanStats stats;
};

// Everything one seed produced.
struct SeedRun {
  std::uint64_t seed = 0;
  GroundTruthTrajectory truth;                 // IMU rate
  std::vector<Trajectory> estimates;           // one per scenario estimator
  std::vector<DiagnosticsTable> diagnostics;   // one per scenario estimator (may be empty)
  std::vector<DiagnosticsTable> timing;        // one per scenario estimator (may be empty)
  // One per scenario estimator: its engine switches, none for an estimator
  // without engine selection.
  std::vector<std::optional<std::vector<EngineEvent>>> engine_events;
  std::vector<ImuSample> imu;                  // the measured IMU stream
  estimator::EstimatorContext context;         // what the estimators were told
  std::vector<LidarScanRecord> lidar_scans;    // every LiDAR's scans, in arrival order
  // Per LiDAR (scenario order): each scan's reference alignment risk, at the
  // scan's end (ReferenceAlignmentColumns; empty on a replay, which has no truth).
  std::vector<DiagnosticsTable> references;
  std::vector<CameraFrameRecord> camera_frames;  // every camera's delivered frames
  std::vector<reports::FrameThumbnail> thumbnails;  // the report's frame strip (first seed)
  double wall_s = 0.0;
};

Pose PlacementPose(const WorldPlacement& world) {
  return MakePose(RotZ(world.yaw_deg * std::numbers::pi / 180.0), world.offset_m);
}

estimator::EstimatorContext MakeContext(const Scenario& scenario, const sim::Simulation& sim,
                                        const GroundTruthState& start) {
  const sensors::ImuConfig& imu = scenario.sensors.imu;
  estimator::EstimatorContext c;
  for (const sensors::LidarConfig& lidar : scenario.sensors.lidars) {
    c.lidars.push_back({lidar.name, sim.MountInBody(lidar.mount), lidar.rate_hz, lidar.min_range_m,
                        lidar.max_range_m, lidar.range_noise_m});
  }
  for (const sensors::CameraConfig& camera : scenario.sensors.cameras) {
    estimator::CameraCalibration k;
    k.name = camera.name;
    k.right_name = camera.stereo ? camera.right_name : "";
    k.X_BC = sim.MountInBody(camera.mount) * sensors::CameraInSite();
    k.width = camera.intrinsics.width;
    k.height = camera.intrinsics.height;
    k.fx = camera.intrinsics.fx();
    k.fy = camera.intrinsics.fy();
    // The renderer puts the optical axis at (cx, cy) with pixel centres at
    // half-integers; OpenCV's calibration has them at integers.
    k.cx = camera.intrinsics.cx() - 0.5;
    k.cy = camera.intrinsics.cy() - 0.5;
    k.k1 = camera.distortion.k1;
    k.k2 = camera.distortion.k2;
    k.p1 = camera.distortion.p1;
    k.p2 = camera.distortion.p2;
    k.k3 = camera.distortion.k3;
    k.baseline_m = camera.stereo ? camera.baseline_m : 0.0;
    k.rate_hz = camera.rate_hz;
    c.cameras.push_back(k);
  }
  const Pose X_BI = sim.X_BI();
  c.platform = scenario.platform;
  c.X_BI = X_BI;
  c.gyro_noise_density = imu.noise.gyro_noise_density;
  c.gyro_random_walk = imu.noise.gyro_random_walk;
  c.accel_noise_density = imu.noise.accel_noise_density;
  c.accel_random_walk = imu.noise.accel_random_walk;
  c.gyro_bias_tau_s = imu.noise.gyro_bias_tau_s;
  c.accel_bias_tau_s = imu.noise.accel_bias_tau_s;
  c.imu_rate_hz = imu.rate_hz;
  // The start biases: the turn-on bias plus, for a Gauss-Markov bias, its
  // stationary spread σ_b sqrt(τ/2) (sensors/imu_model.h). The start state
  // itself is handed over exactly, so its uncertainty is zero.
  const auto gm = [](double sigma_b, double tau_s) {
    return tau_s > 0.0 ? sigma_b * std::sqrt(0.5 * tau_s) : 0.0;
  };
  c.initial_gyro_bias_sigma = std::hypot(imu.noise.gyro_turn_on_bias,
                                         gm(imu.noise.gyro_random_walk, imu.noise.gyro_bias_tau_s));
  c.initial_accel_bias_sigma = std::hypot(imu.noise.accel_turn_on_bias,
                                          gm(imu.noise.accel_random_walk, imu.noise.accel_bias_tau_s));
  c.t0 = start.t;
  c.X_WB0 = start.X_WB;
  c.v_WB0_W = start.v_WB_W;
  return c;
}

json PoseJson(const Pose& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"p", {X.translation().x(), X.translation().y(), X.translation().z()}},
          {"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

Pose PoseFromJson(const json& j) {
  const auto& p = j.at("p");
  const auto& q = j.at("q_wxyz");
  return MakePose(Eigen::Quaterniond(q[0].get<double>(), q[1].get<double>(), q[2].get<double>(),
                                     q[3].get<double>()),
                  Eigen::Vector3d(p[0].get<double>(), p[1].get<double>(), p[2].get<double>()));
}

// What a robot knows before it moves, recorded so a replay tells the
// estimators exactly what the live run told them.
json ContextJson(const estimator::EstimatorContext& c) {
  json lidars = json::array();
  for (const auto& l : c.lidars) {
    lidars.push_back({{"name", l.name},
                      {"X_BS", PoseJson(l.X_BS)},
                      {"rate_hz", l.rate_hz},
                      {"min_range_m", l.min_range_m},
                      {"max_range_m", l.max_range_m},
                      {"range_noise_m", l.range_noise_m}});
  }
  json cameras = json::array();
  for (const auto& k : c.cameras) {
    cameras.push_back({{"name", k.name},
                       {"right_name", k.right_name},
                       {"X_BC", PoseJson(k.X_BC)},
                       {"width", k.width},
                       {"height", k.height},
                       {"fx", k.fx},
                       {"fy", k.fy},
                       {"cx", k.cx},
                       {"cy", k.cy},
                       {"distortion", {k.k1, k.k2, k.p1, k.p2, k.k3}},
                       {"baseline_m", k.baseline_m},
                       {"rate_hz", k.rate_hz}});
  }
  return {{"platform", c.platform},
          {"X_BI", PoseJson(c.X_BI)},
          {"lidars", lidars},
          {"cameras", cameras},
          {"X_WB0", PoseJson(c.X_WB0)},
          {"v_WB0_W", {c.v_WB0_W.x(), c.v_WB0_W.y(), c.v_WB0_W.z()}},
          {"t0_ns", c.t0},
          {"imu_rate_hz", c.imu_rate_hz},
          {"gyro_bias_tau_s", c.gyro_bias_tau_s},
          {"accel_bias_tau_s", c.accel_bias_tau_s},
          {"initial_gyro_bias_sigma", c.initial_gyro_bias_sigma},
          {"initial_accel_bias_sigma", c.initial_accel_bias_sigma},
          {"initial_attitude_sigma_rad", c.initial_attitude_sigma_rad},
          {"initial_position_sigma_m", c.initial_position_sigma_m},
          {"initial_velocity_sigma_mps", c.initial_velocity_sigma_mps},
          {"gyro_noise_density", c.gyro_noise_density},
          {"gyro_random_walk", c.gyro_random_walk},
          {"accel_noise_density", c.accel_noise_density},
          {"accel_random_walk", c.accel_random_walk}};
}

estimator::EstimatorContext ContextFromJson(const json& j) {
  estimator::EstimatorContext c;
  c.platform = j.value("platform", "");  // absent in recordings made before it was recorded
  c.X_BI = PoseFromJson(j.at("X_BI"));
  c.X_WB0 = PoseFromJson(j.at("X_WB0"));
  const auto& v = j.at("v_WB0_W");
  c.v_WB0_W = {v[0].get<double>(), v[1].get<double>(), v[2].get<double>()};
  c.t0 = j.at("t0_ns").get<Timestamp>();
  c.imu_rate_hz = j.at("imu_rate_hz").get<double>();
  c.gyro_bias_tau_s = j.at("gyro_bias_tau_s").get<double>();
  c.accel_bias_tau_s = j.at("accel_bias_tau_s").get<double>();
  c.initial_gyro_bias_sigma = j.at("initial_gyro_bias_sigma").get<double>();
  c.initial_accel_bias_sigma = j.at("initial_accel_bias_sigma").get<double>();
  c.initial_attitude_sigma_rad = j.at("initial_attitude_sigma_rad").get<double>();
  c.initial_position_sigma_m = j.at("initial_position_sigma_m").get<double>();
  c.initial_velocity_sigma_mps = j.at("initial_velocity_sigma_mps").get<double>();
  c.gyro_noise_density = j.at("gyro_noise_density").get<double>();
  c.gyro_random_walk = j.at("gyro_random_walk").get<double>();
  c.accel_noise_density = j.at("accel_noise_density").get<double>();
  c.accel_random_walk = j.at("accel_random_walk").get<double>();
  for (const auto& l : j.at("lidars")) {
    c.lidars.push_back({l.at("name").get<std::string>(), PoseFromJson(l.at("X_BS")), l.at("rate_hz").get<double>(),
                        l.at("min_range_m").get<double>(), l.at("max_range_m").get<double>(),
                        l.at("range_noise_m").get<double>()});
  }
  // Absent in recordings made before cameras were recorded.
  for (const auto& k : j.value("cameras", json::array())) {
    estimator::CameraCalibration cam;
    cam.name = k.at("name").get<std::string>();
    cam.right_name = k.at("right_name").get<std::string>();
    cam.X_BC = PoseFromJson(k.at("X_BC"));
    cam.width = k.at("width").get<int>();
    cam.height = k.at("height").get<int>();
    cam.fx = k.at("fx").get<double>();
    cam.fy = k.at("fy").get<double>();
    cam.cx = k.at("cx").get<double>();
    cam.cy = k.at("cy").get<double>();
    const auto& d = k.at("distortion");
    cam.k1 = d[0].get<double>();
    cam.k2 = d[1].get<double>();
    cam.p1 = d[2].get<double>();
    cam.p2 = d[3].get<double>();
    cam.k3 = d[4].get<double>();
    cam.baseline_m = k.at("baseline_m").get<double>();
    cam.rate_hz = k.at("rate_hz").get<double>();
    c.cameras.push_back(cam);
  }
  return c;
}

// The scenario's estimators, fed in timestamp order, with the estimate each
// publishes after every IMU sample.
class EstimatorBank {
 public:
  using Observer = std::function<void(const std::string& kind, const std::string& sensor, Timestamp stamp)>;

  EstimatorBank(const std::vector<EstimatorSpec>& specs, const estimator::EstimatorContext& context,
                std::size_t expected_samples, Observer observer = nullptr)
      : trajectories_(specs.size()), observer_(std::move(observer)) {
    for (const auto& spec : specs) {
      estimators_.push_back(estimator::CreateEstimator(spec.type, spec.name, spec.params, context));
    }
    for (auto& trajectory : trajectories_) trajectory.reserve(expected_samples);
  }

  void AddImu(const ImuSample& sample) {
    if (observer_) observer_("imu", "", sample.t);
    for (std::size_t e = 0; e < estimators_.size(); ++e) {
      estimators_[e]->AddImu(sample);
      trajectories_[e].push_back(estimators_[e]->Estimate());
    }
  }

  void AddLidar(const LidarScan& scan) {
    if (observer_) observer_("lidar", scan.sensor, scan.t_start);
    for (auto& e : estimators_) e->AddLidar(scan);
  }

  void AddImage(const CameraFrame& frame) {
    if (observer_) observer_("camera", frame.sensor, frame.t);
    for (auto& e : estimators_) e->AddImage(frame);
  }

  std::vector<Trajectory> TakeTrajectories() { return std::move(trajectories_); }

  // Each estimator's per-update diagnostics and stage timing (empty tables
  // for estimators without updates).
  std::vector<DiagnosticsTable> Diagnostics() const {
    std::vector<DiagnosticsTable> out;
    for (const auto& e : estimators_) out.push_back(e->UpdateDiagnostics() ? *e->UpdateDiagnostics() : DiagnosticsTable{});
    return out;
  }
  std::vector<std::optional<std::vector<EngineEvent>>> EngineEvents() const {
    std::vector<std::optional<std::vector<EngineEvent>>> out;
    for (const auto& e : estimators_) {
      out.push_back(e->EngineEvents() ? std::optional(*e->EngineEvents()) : std::nullopt);
    }
    return out;
  }
  std::vector<DiagnosticsTable> Timing() const {
    std::vector<DiagnosticsTable> out;
    for (const auto& e : estimators_) out.push_back(e->UpdateTiming() ? *e->UpdateTiming() : DiagnosticsTable{});
    return out;
  }

 private:
  std::vector<std::unique_ptr<estimator::Estimator>> estimators_;
  std::vector<Trajectory> trajectories_;
  Observer observer_;
};

// The reference alignment table of the LiDAR estimator `e` registers (its
// `lidar` parameter, empty for the first) in `run`, or null (no such
// parameter, or no truth).
const DiagnosticsTable* ReferenceOf(const Scenario& scenario, std::size_t e, const SeedRun& run) {
  const auto it = scenario.estimators[e].params.find("lidar");
  if (it == scenario.estimators[e].params.end() || !std::holds_alternative<std::string>(it->second)) return nullptr;
  // An empty name is the scenario's first LiDAR.
  const std::string& name = std::get<std::string>(it->second);
  for (std::size_t r = 0; r < scenario.sensors.lidars.size() && r < run.references.size(); ++r) {
    if ((name.empty() ? r == 0 : scenario.sensors.lidars[r].name == name) && !run.references[r].rows.empty()) {
      return &run.references[r];
    }
  }
  return nullptr;
}

// The run options' delivery observer bound to one seed (none when unset).
EstimatorBank::Observer SeedObserver(const RunOptions& options, std::uint64_t seed) {
  if (!options.on_delivery) return nullptr;
  return [&options, seed](const std::string& kind, const std::string& sensor, Timestamp stamp) {
    options.on_delivery(seed, kind, sensor, stamp);
  };
}

// One LiDAR in the run loop: the sensor, the physics samples of the scan
// under way, and the bodies whose poses the scan needs.
struct LidarRig {
  std::unique_ptr<sensors::Lidar> lidar;
  Eigen::Matrix3d R_BS = Eigen::Matrix3d::Identity();  // the mount's rotation
  std::vector<int> moving_ids;  // simulation body ids, lidar->moving_bodies() order
  std::vector<sensors::LidarMotionSample> motion;
  std::int64_t index = 0;  // next scan
  Timestamp start = 0;     // its start time
};

// A scan waiting to reach the estimators at its arrival time (the end of its
// sweep, when a driver publishes it).
struct PendingScan {
  Timestamp arrival = 0;
  LidarScan scan;
};

// `threads`: the cores a LiDAR may cast on (the output does not depend on it).
std::vector<LidarRig> MakeLidars(const Scenario& scenario, const sim::Simulation& sim, std::uint64_t seed,
                                 int threads) {
  std::vector<LidarRig> rigs;
  for (const sensors::LidarConfig& config : scenario.sensors.lidars) {
    LidarRig rig;
    const Pose X_BS = sim.MountInBody(config.mount);
    rig.lidar = std::make_unique<sensors::Lidar>(config, sim.mjcf(), "base", X_BS, seed, threads);
    rig.R_BS = X_BS.linear();
    for (const auto& name : rig.lidar->moving_bodies()) rig.moving_ids.push_back(sim.FindBody(name));
    rigs.push_back(std::move(rig));
  }
  return rigs;
}

// Adds the physics sample at t to every LiDAR; casts each scan whose sweep
// is complete into `pending` (and `staging` when recording).
void StepLidars(std::vector<LidarRig>& rigs, const sim::Simulation& sim, const GroundTruthState& truth,
                const sensors::Medium& medium, const sensors::LidarOcclusionSchedule& occlusion,
                const fs::path& staging,
                std::vector<PendingScan>& pending, std::vector<LidarScanRecord>& records,
                std::vector<DiagnosticsTable>& references) {
  for (std::size_t r = 0; r < rigs.size(); ++r) {
    LidarRig& rig = rigs[r];
    sensors::LidarMotionSample sample;
    sample.t = truth.t;
    sample.X_WB = truth.X_WB;
    for (const int id : rig.moving_ids) sample.X_W_moving.push_back(sim.BodyPose(id));
    rig.motion.push_back(std::move(sample));
    const Timestamp end = rig.start + rig.lidar->period();
    if (truth.t < end) continue;
    sensors::LabeledScan scan = rig.lidar->Scan(rig.index, rig.start, rig.motion, medium, occlusion);
    records.push_back({r, rig.start, scan.stats});
    references[r].Add(end, ReferenceAlignmentValues(ComputeReferenceAlignment(scan, rig.R_BS)));
    if (!staging.empty()) {
      std::vector<std::uint8_t> labels(scan.labels.size());
      for (std::size_t i = 0; i < labels.size(); ++i) labels[i] = static_cast<std::uint8_t>(scan.labels[i]);
      reports::WritePcd(staging / rig.lidar->config().name / (std::to_string(rig.start) + ".pcd"),
                        scan.scan, labels);
    }
    pending.push_back({end, std::move(scan.scan)});
    // The next sweep starts where this one ended: keep the sample at its start.
    rig.motion.erase(rig.motion.begin(), rig.motion.end() - 1);
    ++rig.index;
    rig.start = end;
  }
}

// The counts of a recorded scan, from its labels (a ray has at most one
// return of each label).
sensors::LidarScanStats StatsOf(const reports::PcdScan& pcd, const sensors::LidarConfig& lidar) {
  sensors::LidarScanStats stats;
  stats.rays = lidar.RaysPerScan();
  for (std::size_t i = 0; i < pcd.labels.size(); ++i) {
    if (pcd.labels[i] > static_cast<std::uint8_t>(sensors::ReturnLabel::kSensorCover)) {
      throw InputError("a recorded scan of " + lidar.name + ": label = " + std::to_string(pcd.labels[i]) +
                       " at point " + std::to_string(i) + ": must be 0 (hard), 1 (medium) or 2 (cover)");
    }
    const auto label = static_cast<sensors::ReturnLabel>(pcd.labels[i]);
    stats.hard_returns += label == sensors::ReturnLabel::kHardTarget;
    stats.medium_returns += label == sensors::ReturnLabel::kMedium;
    stats.cover_returns += label == sensors::ReturnLabel::kSensorCover;
    stats.intensity_sum += pcd.scan.points[i].intensity;
  }
  stats.points = static_cast<std::int64_t>(pcd.labels.size());
  return stats;
}

// Feeds the pending scans and frames that arrive at or before `t` to the
// estimators in arrival order; at equal arrival, scans before frames, each
// in the order they were taken (a replay orders them by the same rule).
void DeliverPending(std::vector<PendingScan>& scans, std::vector<PendingFrame>& frames, Timestamp t,
                    EstimatorBank& bank) {
  std::stable_sort(scans.begin(), scans.end(),
                   [](const PendingScan& a, const PendingScan& b) { return a.arrival < b.arrival; });
  std::stable_sort(frames.begin(), frames.end(),
                   [](const PendingFrame& a, const PendingFrame& b) { return a.arrival < b.arrival; });
  std::size_t s = 0, f = 0;
  while (true) {
    const bool scan_due = s < scans.size() && scans[s].arrival <= t;
    const bool frame_due = f < frames.size() && frames[f].arrival <= t;
    if (!scan_due && !frame_due) break;
    if (scan_due && (!frame_due || scans[s].arrival <= frames[f].arrival)) {
      bank.AddLidar(scans[s++].scan);
    } else {
      bank.AddImage(frames[f++].frame);
    }
  }
  scans.erase(scans.begin(), scans.begin() + static_cast<std::ptrdiff_t>(s));
  frames.erase(frames.begin(), frames.begin() + static_cast<std::ptrdiff_t>(f));
}

// `staging`: where recorded scans go during the run ("" records nothing);
// `sensor_threads`: the cores each ray-casting sensor may use; `observer`
// sees every delivery.
SeedRun RunSeed(const Scenario& scenario, std::uint64_t seed, std::atomic<std::int64_t>* progress,
                const fs::path& staging, int sensor_threads, const EstimatorBank::Observer& observer) {
  const auto wall_start = std::chrono::steady_clock::now();
  sim::SimulationConfig config;
  config.world = scenario.world.name;
  config.X_WA = PlacementPose(scenario.world);
  config.platform = scenario.platform;
  for (const auto& w : scenario.route.waypoints) config.route.push_back({w.p_W, w.speed_mps, w.dwell_s});
  config.route_closed = scenario.route.closed;
  config.physics_rate_hz = scenario.physics_rate_hz;
  sim::Simulation sim(config);

  const sensors::ImuConfig& imu_config = scenario.sensors.imu;
  sensors::ImuModel imu(imu_config, seed);
  const auto imu_every = static_cast<std::int64_t>(std::llround(scenario.physics_rate_hz / imu_config.rate_hz));
  const auto steps = static_cast<std::int64_t>(std::llround(scenario.duration_s * scenario.physics_rate_hz));
  std::vector<LidarRig> lidars = MakeLidars(scenario, sim, seed, sensor_threads);
  const sensors::Medium medium = BuildMedium(scenario);
  const sensors::LidarOcclusionSchedule occlusion = LidarOcclusionScheduleOf(scenario);
  std::vector<PendingScan> pending;
  CameraRigs cameras(scenario, sim, seed, staging, seed == scenario.seed);
  std::vector<PendingFrame> pending_frames;

  SeedRun run;
  run.seed = seed;
  run.references.assign(lidars.size(), DiagnosticsTable{ReferenceAlignmentColumns(), {}, {}});
  run.truth.reserve(static_cast<std::size_t>(steps / imu_every + 1));
  run.imu.reserve(run.truth.capacity());
  // The IMU samples the physics internally at the physics rate and reports
  // the mean over its sample period, centred on the sample's time (a boxcar
  // anti-aliasing decimator, as MEMS IMUs filter before decimating). Sample
  // j at step c = j n averages steps [c - n/2, c - n/2 + n - 1]; the physics
  // runs n/2 steps past the end to complete the last window.
  const std::int64_t half = imu_every / 2;
  std::vector<sim::SimSample> window;
  window.reserve(static_cast<std::size_t>(imu_every));
  GroundTruthState centre_truth;
  std::optional<EstimatorBank> bank;
  double noise_scale = 1.0;
  const std::int64_t window_end = imu_every - 1 - half;  // offset of a window's last step
  for (std::int64_t k = 0; k < steps + imu_every; ++k) {
    const sim::SimSample sample = sim.Step();
    // LiDAR sweeps end within the run (a scan ending after it is not cast).
    if (sample.truth.t <= FromSeconds(scenario.duration_s)) {
      StepLidars(lidars, sim, sample.truth, medium, occlusion, staging, pending, run.lidar_scans,
                 run.references);
      cameras.Step(sim, sample.truth, medium, pending_frames);
    }
    if (k % imu_every == 0) centre_truth = sample.truth;
    window.push_back(sample);
    if (k < window_end || (k - window_end) % imu_every != 0) continue;
    if ((k - window_end) >= steps) break;  // the centre step c = k - window_end is past the end
    Eigen::Vector3d w_mean = Eigen::Vector3d::Zero(), f_mean = Eigen::Vector3d::Zero();
    for (const auto& s : window) {
      w_mean += s.w_WI_I;
      f_mean += s.f_I + s.f_mount_I;
    }
    w_mean /= static_cast<double>(window.size());
    f_mean /= static_cast<double>(window.size());
    window.clear();
    const double scale = ImuNoiseScaleAt(scenario, ToSeconds(centre_truth.t));
    if (scale != noise_scale) {
      imu.SetNoiseScale(scale);
      noise_scale = scale;
    }
    if (!bank) {
      // What the robot knows before it moves: its calibration and start state.
      // Through its recorded form, so a replay hands over the same bits.
      run.context = ContextFromJson(ContextJson(MakeContext(scenario, sim, centre_truth)));
      bank.emplace(scenario.estimators, run.context, run.truth.capacity(), observer);
    }
    run.imu.push_back(imu.Measure(centre_truth.t, w_mean, f_mean));
    // Scans that arrived before this IMU sample's stamp go first (timestamp
    // order, on the stamps the estimators see, as a replay orders them).
    DeliverPending(pending, pending_frames, run.imu.back().t - 1, *bank);
    run.truth.push_back(centre_truth);
    bank->AddImu(run.imu.back());
    if (progress != nullptr) progress->fetch_add(imu_every, std::memory_order_relaxed);
  }
  run.estimates = bank->TakeTrajectories();
  run.diagnostics = bank->Diagnostics();
  run.timing = bank->Timing();
  run.engine_events = bank->EngineEvents();
  run.camera_frames = cameras.TakeRecords();
  run.thumbnails = cameras.TakeThumbnails();
  run.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return run;
}

// Runs of consecutive truth samples inside a zone, as time intervals.
std::vector<eval::Interval> ZoneIntervals(const GroundTruthTrajectory& truth, const sim::Zone& zone,
                                          const Pose& X_WA) {
  std::vector<eval::Interval> out;
  const Pose X_AW = X_WA.inverse();
  bool inside = false;
  for (const auto& s : truth) {
    const bool in = zone.Contains(X_AW * s.X_WB.translation());
    if (in && !inside) out.push_back({s.t, s.t});
    if (in) out.back().to = s.t;
    inside = in;
  }
  return out;
}

// The time intervals a window selects (empty = the whole run).
std::vector<eval::Interval> WindowIntervals(const eval::Window& window, const Scenario& scenario,
                                            const sim::WorldInfo& world,
                                            const GroundTruthTrajectory& truth) {
  switch (window.kind) {
    case eval::Window::Kind::kWhole: return {};
    case eval::Window::Kind::kTimes: return {{FromSeconds(window.from_s), FromSeconds(window.to_s)}};
    case eval::Window::Kind::kDuring:
      for (const auto& e : scenario.degradations) {
        if (e.name == window.name) return {{FromSeconds(e.from_s), FromSeconds(e.to_s)}};
      }
      break;
    case eval::Window::Kind::kInZone:
      for (const auto& z : world.zones) {
        if (z.name == window.name) {
          auto intervals = ZoneIntervals(truth, z, PlacementPose(scenario.world));
          // A window the platform never enters selects nothing: metrics are NaN.
          if (intervals.empty()) intervals.push_back({-2, -1});
          return intervals;
        }
      }
      break;
  }
  throw InputError("window " + eval::DescribeWindow(window) + ": unknown event or zone");
}

// Sensor-model metrics of one seed's IMU stream: noise densities and random
// walks read off the Allan deviation, and their ratios to the configured values.
std::map<std::string, double> SensorMetrics(const std::vector<ImuSample>& imu,
                                            const sensors::ImuConfig& config) {
  std::map<std::string, double> out;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& name : SensorMetricNames()) {
    if (name.rfind("imu_", 0) == 0) out[name] = nan;
  }
  if (imu.size() < 1000) return out;
  const double dt = 1.0 / config.rate_hz;
  const auto clusters = eval::LogSpacedClusterSizes(imu.size(), 10);
  double density[2] = {0, 0}, walk[2] = {0, 0};
  bool have_walk = true;
  std::vector<double> x(imu.size());
  for (int sensor = 0; sensor < 2; ++sensor) {
    for (int axis = 0; axis < 3; ++axis) {
      for (std::size_t i = 0; i < imu.size(); ++i) {
        x[i] = sensor == 0 ? imu[i].w_I[axis] : imu[i].a_I[axis];
      }
      const auto points = eval::AllanDeviation(x, dt, clusters);
      density[sensor] += eval::NoiseDensityFromAllan(points) / 3.0;
      try {
        walk[sensor] += eval::RandomWalkFromAllan(points) / 3.0;
      } catch (const std::invalid_argument&) {
        have_walk = false;  // record too short for the +½ slope
      }
    }
  }
  const auto ratio = [&](double value, double configured) {
    return configured > 0.0 ? value / configured : nan;
  };
  out["imu_gyro_noise_density"] = density[0];
  out["imu_accel_noise_density"] = density[1];
  out["imu_gyro_noise_density_ratio"] = ratio(density[0], config.noise.gyro_noise_density);
  out["imu_accel_noise_density_ratio"] = ratio(density[1], config.noise.accel_noise_density);
  if (have_walk) {
    out["imu_gyro_random_walk"] = walk[0];
    out["imu_accel_random_walk"] = walk[1];
    out["imu_gyro_random_walk_ratio"] = ratio(walk[0], config.noise.gyro_random_walk);
    out["imu_accel_random_walk_ratio"] = ratio(walk[1], config.noise.accel_random_walk);
  }
  return out;
}

std::map<std::string, std::string> SensorMetricDefinitions() {
  return {
      {"imu_gyro_noise_density", "gyro white-noise density read off the Allan deviation of the recorded stream (slope -1/2 fit for tau <= 0.1 s, value at tau = 1 s), mean of the 3 axes, rad/s/sqrt(Hz)"},
      {"imu_accel_noise_density", "accelerometer white-noise density read off the Allan deviation, mean of the 3 axes, m/s^2/sqrt(Hz)"},
      {"imu_gyro_random_walk", "gyro bias random walk read off the Allan deviation (slope +1/2 fit for tau >= 100 s, sigma_b = adev sqrt(3/tau)), mean of the 3 axes, rad/s^2/sqrt(Hz)"},
      {"imu_accel_random_walk", "accelerometer bias random walk read off the Allan deviation, mean of the 3 axes, m/s^3/sqrt(Hz)"},
      {"imu_gyro_noise_density_ratio", "imu_gyro_noise_density divided by the configured gyro noise density"},
      {"imu_accel_noise_density_ratio", "imu_accel_noise_density divided by the configured accelerometer noise density"},
      {"imu_gyro_random_walk_ratio", "imu_gyro_random_walk divided by the configured gyro random walk"},
      {"imu_accel_random_walk_ratio", "imu_accel_random_walk divided by the configured accelerometer random walk"},
      {"lidar_hard_return_fraction", "fraction of LiDAR rays with a return from a hard target (label 0), every LiDAR, scans starting in the window"},
      {"lidar_medium_return_fraction", "fraction of LiDAR rays with a soft return from smoke, fog or dust (label 1)"},
      {"lidar_cover_return_fraction", "fraction of LiDAR rays returned by a cover over the aperture (label 2)"},
      {"lidar_mean_intensity", "mean intensity (0-255) of the LiDAR points"},
      {"lidar_points_per_scan", "mean number of LiDAR points per scan"},
  };
}


// LiDAR metrics over the scans that start inside `window` (all when empty;
// an interval [from, to] takes scans starting in [from, to), as an event is
// active over [from_s, to_s)),
// every LiDAR of the scenario together: fractions of rays with a hard,
// medium or cover return, the mean intensity of the points and the points
// per scan. NaN when no scan falls in the window.
std::map<std::string, double> LidarMetrics(const std::vector<LidarScanRecord>& scans,
                                           const std::vector<eval::Interval>& window) {
  sensors::LidarScanStats sum;
  std::int64_t count = 0;
  for (const auto& scan : scans) {
    const bool inside = window.empty() || std::any_of(window.begin(), window.end(), [&](const eval::Interval& i) {
      return scan.t_start >= i.from && scan.t_start < i.to;
    });
    if (!inside) continue;
    ++count;
    sum.rays += scan.stats.rays;
    sum.hard_returns += scan.stats.hard_returns;
    sum.medium_returns += scan.stats.medium_returns;
    sum.cover_returns += scan.stats.cover_returns;
    sum.intensity_sum += scan.stats.intensity_sum;
    sum.points += scan.stats.points;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto ratio = [&](double a, double b) { return b > 0.0 ? a / b : nan; };
  const auto rays = static_cast<double>(sum.rays);
  return {{"lidar_hard_return_fraction", ratio(static_cast<double>(sum.hard_returns), rays)},
          {"lidar_medium_return_fraction", ratio(static_cast<double>(sum.medium_returns), rays)},
          {"lidar_cover_return_fraction", ratio(static_cast<double>(sum.cover_returns), rays)},
          {"lidar_mean_intensity", ratio(sum.intensity_sum, static_cast<double>(sum.points))},
          {"lidar_points_per_scan", ratio(static_cast<double>(sum.points), static_cast<double>(count))}};
}

// The sensor metrics of one seed over a window: the LiDAR's or the cameras'.
double WindowedSensorMetric(const Scenario& scenario, const SeedRun& run, const std::string& metric,
                            const std::vector<eval::Interval>& window) {
  if (metric.rfind("camera_", 0) == 0) return CameraMetrics(scenario, run.camera_frames, window).at(metric);
  return LidarMetrics(run.lidar_scans, window).at(metric);
}

bool IsSensorMetric(const std::string& metric) {
  const auto names = SensorMetricNames();
  return std::find(names.begin(), names.end(), metric) != names.end();
}


// The folders under sensors/ of the recorded scans and frames.
std::vector<std::string> RecordedStreams(const Scenario& scenario) {
  std::vector<std::string> streams;
  for (const auto& lidar : scenario.sensors.lidars) streams.push_back(lidar.name);
  for (const auto& camera : scenario.sensors.cameras) {
    streams.push_back(camera.name);
    if (camera.stereo) streams.push_back(camera.right_name);
    streams.push_back(DepthStreamName(camera.name));
  }
  return streams;
}

// Folder under a run's output where recorded scans wait for the run to end.
constexpr const char* kStagingDir = ".recording";

// Where seed `index` of a run writes: the folder itself for the first seed,
// seeds/<seed>/ for the others.
fs::path SeedDir(const fs::path& out, const std::vector<std::uint64_t>& seeds, std::size_t index) {
  return index == 0 ? out : out / "seeds" / std::to_string(seeds[index]);
}

// Removes what an earlier run wrote into `out` (and only that), so a
// folder never mixes the outputs of two runs.
void ClearOutputs(const fs::path& out) {
  std::error_code ec;
  if (!fs::is_directory(out, ec)) return;
  for (const char* name : {"report.json", "junit.xml", "report.html", "groundtruth.tum"}) {
    fs::remove(out / name, ec);
  }
  for (const auto& entry : fs::directory_iterator(out, ec)) {
    const std::string file = entry.path().filename().string();
    if (file.rfind("estimate.", 0) == 0 && entry.path().extension() == ".tum") fs::remove(entry.path(), ec);
    if ((file.rfind("diagnostics.", 0) == 0 || file.rfind("timing.", 0) == 0 ||
         file.rfind("alignment_reference.", 0) == 0) &&
        entry.path().extension() == ".csv") {
      fs::remove(entry.path(), ec);
    }
  }
  fs::remove_all(out / "seeds", ec);
  fs::remove_all(out / "sensors", ec);
}

// Metrics, assertions and outputs of a finished set of seeds.
reports::RunReport Evaluate(const Scenario& scenario, std::vector<SeedRun>& runs,
                            const RunOptions& options, double wall_s) {
  const sim::WorldInfo world = sim::LoadWorldInfo(scenario.world.name);
  reports::RunReport report;
  report.scenario_name = scenario.name;
  report.scenario_file = scenario.file;
  report.description = scenario.description;
  report.config = ScenarioToJson(scenario);
  report.metric_definitions = eval::MetricDefinitions();
  for (const auto& [name, text] : eval::DiagnosticsMetricDefinitions()) report.metric_definitions[name] = text;
  for (const auto& [name, text] : eval::EngineMetricDefinitions()) report.metric_definitions[name] = text;
  report.timing.wall_s = wall_s;
  for (const auto& run : runs) {
    report.seeds.push_back(run.seed);
    report.timing.sim_s += scenario.duration_s;
  }

  // Estimates are paired with the truth sample nearest in time, within half
  // an IMU period (the estimate stream is at the IMU rate, DESIGN §1).
  eval::MetricOptions metric_options;
  metric_options.association_tolerance_ns = PeriodFromRate(scenario.sensors.imu.rate_hz) / 2;
  report.evaluation = {{"association_tolerance_ns", static_cast<double>(metric_options.association_tolerance_ns)},
                       {"rpe_delta_m", metric_options.rpe_delta_m},
                       {"rpe_delta_s", metric_options.rpe_delta_s},
                       {"kitti_start_spacing_m", metric_options.kitti_start_spacing_m}};

  // Whole-run metrics of every estimator and seed.
  for (std::size_t e = 0; e < scenario.estimators.size(); ++e) {
    reports::EstimatorResult result;
    result.name = scenario.estimators[e].name;
    result.type = scenario.estimators[e].type;
    for (auto& run : runs) {
      reports::EstimatorSeedResult seed_result;
      seed_result.seed = run.seed;
      seed_result.metrics = eval::ComputeMetrics(run.truth, run.estimates[e], {}, metric_options);
      if (!run.diagnostics[e].columns.empty()) {
        for (const auto& [name, value] :
             eval::DiagnosticsMetrics(run.diagnostics[e], {}, ReferenceOf(scenario, e, run))) {
          seed_result.metrics[name] = value;
        }
      }
      seed_result.estimate = std::move(run.estimates[e]);
      seed_result.diagnostics = std::move(run.diagnostics[e]);
      seed_result.timing = std::move(run.timing[e]);
      seed_result.engine_selection = run.engine_events[e].has_value();
      if (run.engine_events[e]) seed_result.engine_events = std::move(*run.engine_events[e]);
      result.seeds.push_back(std::move(seed_result));
    }
    report.estimators.push_back(std::move(result));
  }

  // Sensor metrics of each seed over the whole run: the LiDAR's always, the
  // IMU's (an Allan analysis) when an assertion asks for them.
  std::vector<std::map<std::string, double>> sensor_metrics(runs.size());
  const bool imu_asked = std::any_of(scenario.expect.begin(), scenario.expect.end(), [](const auto& a) {
    return a.metric.rfind("imu_", 0) == 0;
  });
  for (std::size_t s = 0; s < runs.size(); ++s) {
    if (imu_asked) sensor_metrics[s] = SensorMetrics(runs[s].imu, scenario.sensors.imu);
    if (!scenario.sensors.lidars.empty()) {
      for (const auto& [name, value] : LidarMetrics(runs[s].lidar_scans, {})) sensor_metrics[s][name] = value;
    }
    if (!scenario.sensors.cameras.empty()) {
      for (const auto& [name, value] : CameraMetrics(scenario, runs[s].camera_frames, {})) {
        sensor_metrics[s][name] = value;
      }
    }
  }
  if (!imu_asked && scenario.sensors.lidars.empty() && scenario.sensors.cameras.empty()) sensor_metrics.clear();

  // Assertions: each estimator it names (all when none), metric over its window.
  const std::vector<std::string> diagnostic_names = eval::DiagnosticsMetricNames();
  for (const auto& a : scenario.expect) {
    if (IsSensorMetric(a.metric)) {
      std::vector<double> values;
      for (std::size_t s = 0; s < runs.size(); ++s) {
        if (a.window.kind != eval::Window::Kind::kWhole) {
          const auto window = WindowIntervals(a.window, scenario, world, runs[s].truth);
          values.push_back(WindowedSensorMetric(scenario, runs[s], a.metric, window));
        } else {
          values.push_back(sensor_metrics[s].at(a.metric));
        }
      }
      const auto o = eval::EvaluateAssertion(a, "", values, nullptr);
      report.assertions.push_back({o.expression, a.metric, "", o.comparison, o.value, o.bound, o.passed, o.message});
      continue;
    }
    const auto values_of = [&](const std::string& name) {
      std::vector<double> values;
      for (std::size_t e = 0; e < report.estimators.size(); ++e) {
        const auto& est = report.estimators[e];
        if (est.name != name) continue;
        for (std::size_t s = 0; s < runs.size(); ++s) {
          if (eval::IsEngineMetric(a.metric)) {
            // NaN for an estimator without engine selection.
            const auto& seed = est.seeds[s];
            const auto window = a.window.kind == eval::Window::Kind::kWhole
                                    ? std::vector<eval::Interval>{}
                                    : WindowIntervals(a.window, scenario, world, runs[s].truth);
            const Timestamp start = runs[s].truth.empty() ? 0 : runs[s].truth.front().t;
            const Timestamp end = runs[s].truth.empty() ? 0 : runs[s].truth.back().t;
            values.push_back(seed.engine_selection
                                 ? eval::EngineMetrics(seed.engine_events, a.engine, start, end, window).at(a.metric)
                                 : std::numeric_limits<double>::quiet_NaN());
            continue;
          }
          if (a.window.kind == eval::Window::Kind::kWhole) {
            // Diagnostics metrics of an estimator without diagnostics: NaN.
            const auto found = est.seeds[s].metrics.find(a.metric);
            values.push_back(found == est.seeds[s].metrics.end() ? std::numeric_limits<double>::quiet_NaN()
                                                                 : found->second);
          } else {
            const auto window = WindowIntervals(a.window, scenario, world, runs[s].truth);
            const bool diagnostic =
                std::find(diagnostic_names.begin(), diagnostic_names.end(), a.metric) != diagnostic_names.end();
            values.push_back(diagnostic ? eval::DiagnosticsMetrics(est.seeds[s].diagnostics, window,
                                                                   ReferenceOf(scenario, e, runs[s]))
                                              .at(a.metric)
                                        : eval::ComputeMetrics(runs[s].truth, est.seeds[s].estimate, window,
                                                               metric_options)
                                              .at(a.metric));
          }
        }
      }
      return values;
    };
    std::vector<std::string> names;
    if (a.estimator.empty()) {
      // Every estimator but the one a ratio is taken to.
      for (const auto& est : scenario.estimators) {
        if (est.name != a.max_ratio_to) names.push_back(est.name);
      }
    } else {
      names.push_back(a.estimator);
    }
    for (const auto& name : names) {
      const auto values = values_of(name);
      std::vector<double> other;
      if (!a.max_ratio_to.empty()) other = values_of(a.max_ratio_to);
      const auto o = eval::EvaluateAssertion(a, name, values, a.max_ratio_to.empty() ? nullptr : &other);
      report.assertions.push_back({o.expression, a.metric, name, o.comparison, o.value, o.bound, o.passed, o.message});
    }
  }

  report.sensor_metrics = std::move(sensor_metrics);
  for (const auto& [name, text] : SensorMetricDefinitions()) report.metric_definitions[name] = text;
  for (const auto& [name, text] : CameraMetricDefinitions()) report.metric_definitions[name] = text;
  if (!runs.empty()) report.frames = std::move(runs.front().thumbnails);

  // Timeline of seed 0: degradation events and zone visits.
  for (const auto& e : scenario.degradations) report.timeline.push_back({e.name, e.type, e.from_s, e.to_s});
  for (const auto& zone : world.zones) {
    for (const auto& i : ZoneIntervals(runs.front().truth, zone, PlacementPose(scenario.world))) {
      report.timeline.push_back({zone.name, "zone", ToSeconds(i.from), ToSeconds(i.to)});
    }
  }
  for (auto& run : runs) report.truth.push_back(std::move(run.truth));

  if (!options.out_dir.empty()) {
    const fs::path out(options.out_dir);
    ClearOutputs(out);
    fs::create_directories(out);
    for (std::size_t s = 0; s < report.seeds.size(); ++s) {
      const fs::path dir = SeedDir(out, report.seeds, s);
      fs::create_directories(dir);
      reports::WriteTum(dir / "groundtruth.tum", report.truth[s]);
      for (const auto& est : report.estimators) {
        reports::WriteTum(dir / ("estimate." + est.name + ".tum"), est.seeds[s].estimate);
        if (!est.seeds[s].diagnostics.columns.empty()) {
          reports::WriteDiagnosticsCsv(dir / ("diagnostics." + est.name + ".csv"), est.seeds[s].diagnostics);
          reports::WriteDiagnosticsCsv(dir / ("timing." + est.name + ".csv"), est.seeds[s].timing);
        }
      }
      for (std::size_t r = 0; r < runs[s].references.size(); ++r) {
        if (runs[s].references[r].rows.empty()) continue;
        reports::WriteDiagnosticsCsv(dir / ("alignment_reference." + scenario.sensors.lidars[r].name + ".csv"),
                                     runs[s].references[r]);
      }
    }
    if (options.record) {
      for (std::size_t s = 0; s < runs.size(); ++s) {
        const fs::path dir = SeedDir(out, report.seeds, s) / "sensors";
        fs::create_directories(dir);
        reports::WriteImuCsv(dir / (scenario.sensors.imu.name + ".csv"), runs[s].imu);
        const fs::path staged = out / kStagingDir / std::to_string(runs[s].seed);
        for (const auto& stream : RecordedStreams(scenario)) {
          std::error_code ec;
          if (fs::is_directory(staged / stream, ec)) {
            fs::rename(staged / stream, dir / stream);
          } else {
            fs::create_directories(dir / stream);  // a run too short for one scan or frame
          }
        }
        reports::WriteTextFile(dir / "context.json", ContextJson(runs[s].context).dump(2) + "\n");
      }
    }
    reports::WriteReportJson(out / "report.json", report);
    reports::WriteJunit(out / "junit.xml", {report});
    reports::WriteHtmlReport(out / "report.html", report);
  }
  return report;
}

// Prints progress on stderr while `work` runs: a bar on a terminal, a line
// per 10 % otherwise.
template <typename Work>
void WithProgress(bool enabled, const std::string& label, std::int64_t total,
                  std::atomic<std::int64_t>& done, Work work) {
  if (!enabled || total <= 0) {
    work();
    return;
  }
  std::atomic<bool> finished{false};
  std::thread printer([&] {
    const bool tty = isatty(STDERR_FILENO) != 0;
    int last_decile = -1;
    while (!finished.load()) {
      const double f = std::min(1.0, static_cast<double>(done.load()) / static_cast<double>(total));
      if (tty) {
        const int width = 30;
        const int filled = static_cast<int>(f * width);
        std::fprintf(stderr, "\r%s [%s%s] %3d%%", label.c_str(), std::string(static_cast<std::size_t>(filled), '#').c_str(),
                     std::string(static_cast<std::size_t>(width - filled), ' ').c_str(), static_cast<int>(f * 100));
      } else if (static_cast<int>(f * 10) > last_decile) {
        last_decile = static_cast<int>(f * 10);
        std::fprintf(stderr, "%s: %d%%\n", label.c_str(), last_decile * 10);
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    if (tty) {
      std::fprintf(stderr, "\r%s [%s] 100%%\n", label.c_str(), std::string(30, '#').c_str());
    } else if (last_decile < 10) {
      std::fprintf(stderr, "%s: 100%%\n", label.c_str());
    }
  });
  try {
    work();
  } catch (...) {
    finished = true;
    printer.join();
    throw;
  }
  finished = true;
  printer.join();
}

}  // namespace

std::vector<std::string> SensorMetricNames() {
  return {"imu_gyro_noise_density",      "imu_accel_noise_density",
          "imu_gyro_random_walk",        "imu_accel_random_walk",
          "imu_gyro_noise_density_ratio", "imu_accel_noise_density_ratio",
          "imu_gyro_random_walk_ratio",  "imu_accel_random_walk_ratio",
          "lidar_hard_return_fraction",  "lidar_medium_return_fraction",
          "lidar_cover_return_fraction", "lidar_mean_intensity",
          "lidar_points_per_scan",       "camera_mean_intensity",
          "camera_contrast",             "camera_corners",
          "camera_dropped_fraction"};
}

Catalog BuildCatalog() {
  Catalog catalog;
  for (const auto& name : sim::WorldNames()) {
    const sim::WorldInfo info = sim::LoadWorldInfo(name);
    WorldInfo& w = catalog.worlds[name];
    for (const auto& z : info.zones) w.zones.push_back(z.name);
    w.materials = info.materials;
    for (const auto& r : info.routes) {
      RouteInfo& route = w.routes[r.name];
      route.platforms = r.platforms;
      for (const auto& p : r.points) route.waypoints.push_back({p.p_W, p.speed_mps, p.dwell_s});
      route.closed = r.closed;
    }
  }
  catalog.platforms = sim::PlatformNames();
  for (const auto& platform : catalog.platforms) {
    catalog.platform_materials[platform] = sim::MjcfMaterialNames(sim::PlatformMjcfPath(platform));
  }
  for (const auto& preset : sensors::ImuPresetNames()) {
    catalog.imu_presets[preset] = *sensors::FindImuPreset(preset);
  }
  for (const auto& preset : sensors::LidarPresetNames()) {
    catalog.lidar_presets[preset] = sensors::LidarPreset(preset);
  }
  for (const auto& preset : sensors::CameraPresetNames()) {
    catalog.camera_presets[preset] = sensors::CameraPreset(preset);
  }
  catalog.estimator_types = estimator::EstimatorTypes();
  catalog.degradation_types = DegradationTypes();
  catalog.metrics = eval::MetricNames();
  for (const auto& m : eval::DiagnosticsMetricNames()) catalog.metrics.push_back(m);
  for (const auto& m : SensorMetricNames()) catalog.metrics.push_back(m);
  for (const auto& m : eval::EngineMetricNames()) catalog.metrics.push_back(m);
  return catalog;
}

// Runs every seed of `scenario`, options.threads at a time, each into its
// own SeedRun (recorded scans under staging/<seed> when staging is set).
// Throws InputError or RunError naming the first seed that failed.
std::vector<SeedRun> RunSeeds(const Scenario& scenario, const RunOptions& options, const fs::path& staging) {
  std::vector<SeedRun> runs(static_cast<std::size_t>(scenario.seeds));
  std::atomic<std::int64_t> done{0};
  const auto steps_per_seed = static_cast<std::int64_t>(std::llround(scenario.duration_s * scenario.physics_rate_hz));
  WithProgress(options.progress, scenario.name, steps_per_seed * scenario.seeds, done, [&] {
    // Seeds are independent: each has its own model, data and random streams,
    // so the thread count changes nothing but the wall time.
    const int threads = std::clamp(options.threads, 1, scenario.seeds);
    // The cores the seeds leave idle go to the LiDARs' ray casting.
    const int sensor_threads =
        std::max(1, static_cast<int>(std::thread::hardware_concurrency()) / threads);
    ParallelFor(scenario.seeds, threads, [&](int i) {
      const std::uint64_t seed = scenario.seed + static_cast<std::uint64_t>(i);
      const std::string where = scenario.name + ": seed " + std::to_string(seed) + ": ";
      try {
        runs[static_cast<std::size_t>(i)] = RunSeed(
            scenario, seed, &done, staging.empty() ? fs::path() : staging / std::to_string(seed), sensor_threads,
            SeedObserver(options, seed));
      } catch (const InputError& e) {
        // Bad input found while building a seed (an unknown mount site)
        // stays bad input.
        throw InputError(where + e.what());
      } catch (const std::exception& e) {
        throw RunError(where + e.what());
      }
    });
  });
  return runs;
}

void CheckRunnable(const Scenario& scenario) {
  // Sensor metrics describe the whole recorded stream, of no estimator.
  for (std::size_t i = 0; i < scenario.expect.size(); ++i) {
    const eval::Assertion& a = scenario.expect[i];
    if (!IsSensorMetric(a.metric)) continue;
    const std::string path = "expect[" + std::to_string(i) + "]";
    if (a.window.kind != eval::Window::Kind::kWhole && a.metric.rfind("imu_", 0) == 0) {
      throw InputError(a.where, path + ".window", eval::DescribeWindow(a.window),
                       "sensor metric " + a.metric + " is computed over the whole run only");
    }
    if (a.metric.rfind("lidar_", 0) == 0 && scenario.sensors.lidars.empty()) {
      throw InputError(a.where, path + ".metric", a.metric, "the scenario has no LiDAR (sensors.lidar)");
    }
    if (a.metric.rfind("camera_", 0) == 0 && scenario.sensors.cameras.empty()) {
      throw InputError(a.where, path + ".metric", a.metric, "the scenario has no camera (sensors.camera)");
    }
    if (!a.estimator.empty() || !a.max_ratio_to.empty()) {
      throw InputError(a.where, path + ".estimator", a.estimator + a.max_ratio_to,
                       "sensor metric " + a.metric + " belongs to no estimator");
    }
  }
  // LiDAR events need a LiDAR to act on.
  for (std::size_t i = 0; i < scenario.degradations.size(); ++i) {
    const DegradationEvent& e = scenario.degradations[i];
    const std::string path = "degradations[" + std::to_string(i) + "]";
    if (e.type.rfind("lidar_", 0) == 0 && scenario.sensors.lidars.empty()) {
      throw InputError(e.where, path + ".type", e.type, "the scenario has no LiDAR (sensors.lidar)");
    }
    static const std::vector<std::string> kCameraEvents = {"lighting", "darkness", "glare", "camera_mask",
                                                          "camera_dirt", "camera_blackout", "frame_drop",
                                                          "exposure"};
    const bool camera_event = std::find(kCameraEvents.begin(), kCameraEvents.end(), e.type) != kCameraEvents.end();
    if (camera_event && scenario.sensors.cameras.empty()) {
      throw InputError(e.where, path + ".type", e.type, "the scenario has no camera (sensors.camera)");
    }
    // A fixed exposure must fit the motion each camera keeps per frame, and
    // two fixed exposures at once would be ambiguous.
    if (e.type == "exposure") {
      for (std::size_t j = 0; j < i; ++j) {
        const DegradationEvent& other = scenario.degradations[j];
        if (other.type == "exposure" && other.from_s < e.to_s && e.from_s < other.to_s) {
          throw InputError(e.where, path + ".from_s", std::to_string(e.from_s),
                           "overlaps exposure event " + other.name + "; a camera takes one fixed exposure at a time");
        }
      }
      for (const auto& camera : scenario.sensors.cameras) {
        const double longest_s = camera.LongestExposureS();
        if (e.params.at("exposure_ms") * 1e-3 > longest_s * (1.0 + 1e-9)) {
          const auto number = [](double x) {
            std::ostringstream text;
            text << x;
            return text.str();
          };
          throw InputError(e.where, path + ".exposure_ms", number(e.params.at("exposure_ms")),
                           "must not exceed camera " + camera.name + "'s longest exposure (" + number(longest_s * 1e3) +
                               " ms: sensors.camera.exposure.max_exposure_ms, or its exposure_ms when longer)");
        }
      }
    }
  }
}

reports::RunReport RunScenario(const Scenario& scenario, const Catalog& /*catalog*/,
                               const RunOptions& options) {
  CheckRunnable(scenario);
  // An earlier run's report must not outlive a run that fails.
  if (!options.out_dir.empty()) ClearOutputs(options.out_dir);
  const auto wall_start = std::chrono::steady_clock::now();
  // Recorded scans are written while the run goes (they do not fit in
  // memory) into a staging folder, moved into place with the other outputs,
  // and removed when the run fails.
  const fs::path staging = options.record && !options.out_dir.empty() &&
                                   (!scenario.sensors.lidars.empty() || !scenario.sensors.cameras.empty())
                               ? fs::path(options.out_dir) / kStagingDir
                               : fs::path();
  std::error_code ec;
  if (!staging.empty()) fs::remove_all(staging, ec);
  struct StagingGuard {
    fs::path path;
    ~StagingGuard() {
      std::error_code ignored;
      if (!path.empty()) fs::remove_all(path, ignored);
    }
  } guard{staging};
  std::vector<SeedRun> runs = RunSeeds(scenario, options, staging);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return Evaluate(scenario, runs, options, wall_s);
}

std::vector<estimator::learned_imu::ImuSequence> RunImuSequences(const Scenario& scenario,
                                                                 const RunOptions& options) {
  namespace li = estimator::learned_imu;
  if (std::abs(scenario.sensors.imu.rate_hz - li::kSampleRateHz) > 1e-9) {
    throw InputError(scenario.file + ": sensors.imu.rate_hz = " + FormatNumber(scenario.sensors.imu.rate_hz) +
                     ": the learned inertial odometry's data must be sampled at " + FormatNumber(li::kSampleRateHz) +
                     " Hz");
  }
  std::vector<SeedRun> runs = RunSeeds(scenario, options, fs::path());
  std::vector<li::ImuSequence> out;
  for (const SeedRun& run : runs) {
    li::ImuSequence seq;
    seq.name = scenario.name + "/" + std::to_string(run.seed);
    seq.platform = scenario.platform;
    seq.X_BI = run.context.X_BI;
    const Trajectory& estimate = run.estimates.front();
    seq.samples.reserve(run.imu.size());
    for (std::size_t j = 0; j < run.imu.size(); ++j) {
      li::SequenceSample s;
      s.t = run.imu[j].t;
      s.w_I = run.imu[j].w_I;
      s.a_I = run.imu[j].a_I;
      s.q_WB_est = Eigen::Quaterniond(estimate[j].X_WB.rotation());
      s.b_g_I = estimate[j].b_g_I;
      s.b_a_I = estimate[j].b_a_I;
      s.p_WB = run.truth[j].X_WB.translation();
      s.q_WB = Eigen::Quaterniond(run.truth[j].X_WB.rotation());
      seq.samples.push_back(s);
    }
    out.push_back(std::move(seq));
  }
  return out;
}

estimator::EstimatorContext ReadEstimatorContext(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw InputError(path.string() + ": cannot be read");
  try {
    return ContextFromJson(json::parse(in));
  } catch (const json::exception& e) {
    throw InputError(path.string() + ": " + e.what());
  }
}

reports::RunReport ReplayRun(const std::string& run_dir, const Catalog& catalog,
                             const std::vector<std::string>& estimator_types,
                             const RunOptions& options) {
  const auto wall_start = std::chrono::steady_clock::now();
  const fs::path dir(run_dir);
  std::error_code ec;
  if (!options.out_dir.empty() && fs::equivalent(dir, options.out_dir, ec)) {
    throw InputError("--out = " + options.out_dir +
                     ": a replay must not write over the run it replays; choose another folder");
  }
  const fs::path report_path = dir / "report.json";
  std::ifstream in(report_path);
  if (!in) throw InputError(report_path.string() + ": cannot read (is this a run directory?)");
  json report;
  try {
    report = json::parse(in);
  } catch (const json::exception& e) {
    throw InputError(report_path.string() + ": not valid JSON: " + e.what());
  }
  if (!report.contains("config")) throw InputError(report_path.string() + ": config: missing");
  Scenario scenario = ParseScenario(report["config"].dump(), report_path.string() + " (config)", catalog);
  if (!estimator_types.empty()) {
    scenario.estimators.clear();
    for (const auto& type : estimator_types) {
      const auto* spec = estimator::FindEstimatorType(type);
      if (spec == nullptr) {
        throw InputError("--estimator = " + type + ": unknown estimator type; valid: " +
                         estimator::EstimatorTypeList());
      }
      EstimatorSpec e;
      e.name = type;
      e.type = type;
      for (const auto& p : spec->params) e.params[p.name] = p.default_value;
      scenario.estimators.push_back(e);
    }
    // Assertions that named a replaced instance now bound every replayed
    // estimator; a ratio to a replaced instance has nothing to compare with.
    std::vector<eval::Assertion> kept;
    for (eval::Assertion a : scenario.expect) {
      const auto replaced = [&](const std::string& name) {
        return !name.empty() && std::none_of(scenario.estimators.begin(), scenario.estimators.end(),
                                             [&](const EstimatorSpec& e) { return e.name == name; });
      };
      if (replaced(a.max_ratio_to)) {
        log::Warn("replay: dropping the assertion on " + a.metric + " relative to '" +
                  a.max_ratio_to + "', which is not replayed");
        continue;
      }
      if (replaced(a.estimator)) a.estimator.clear();
      kept.push_back(a);
    }
    scenario.expect = kept;
  }
  // Every recorded seed, each fed exactly as the live run fed it.
  std::vector<std::uint64_t> seeds;
  for (const auto& seed : report.at("seeds")) seeds.push_back(seed.get<std::uint64_t>());
  if (seeds.empty()) throw InputError(report_path.string() + ": seeds: empty");
  std::vector<SeedRun> runs;
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    const fs::path seed_dir = SeedDir(dir, seeds, i);
    const fs::path imu_path = seed_dir / "sensors" / (scenario.sensors.imu.name + ".csv");
    const fs::path context_path = seed_dir / "sensors" / "context.json";
    if (!fs::exists(imu_path) || !fs::exists(context_path)) {
      throw InputError(run_dir + ": no recorded sensor streams (" + imu_path.string() + ", " +
                       context_path.string() + "); run with --record");
    }
    SeedRun run;
    run.seed = seeds[i];
    run.imu = reports::ReadImuCsv(imu_path);
    run.context = ReadEstimatorContext(context_path);
    // Ground truth: poses from groundtruth.tum (metrics need no velocities).
    for (const auto& pose : reports::ReadTum(seed_dir / "groundtruth.tum")) {
      GroundTruthState truth;
      truth.t = pose.t;
      truth.X_WB = pose.X_WB;
      run.truth.push_back(truth);
    }
    if (run.truth.empty()) throw InputError((seed_dir / "groundtruth.tum").string() + ": no poses");
    // Recorded scans and frames, each read when it is due, in arrival order
    // as live: at equal arrival scans first, then by sensor, left before right.
    struct RecordedScan {
      Timestamp arrival;
      int kind;  // 0 scan, 1 frame
      Timestamp t_start;
      std::size_t lidar;  // or camera
      int eye = 0;
      fs::path file;
    };
    std::vector<RecordedScan> recorded;
    const auto stamp_of = [](const fs::path& file, const char* what) {
      const std::string stem = file.stem().string();
      Timestamp t = 0;
      const auto [end, parse] = std::from_chars(stem.data(), stem.data() + stem.size(), t);
      if (parse != std::errc() || end != stem.data() + stem.size() || std::to_string(t) != stem) {
        throw InputError(file.string() + ": the file name must be the " + what + " time in ns");
      }
      return t;
    };
    for (std::size_t l = 0; l < scenario.sensors.lidars.size(); ++l) {
      const sensors::LidarConfig& lidar = scenario.sensors.lidars[l];
      const fs::path lidar_dir = seed_dir / "sensors" / lidar.name;
      if (!fs::is_directory(lidar_dir)) {
        throw InputError(run_dir + ": no recorded scans of " + lidar.name + " (" + lidar_dir.string() + ")");
      }
      const Timestamp period = PeriodFromRate(lidar.rate_hz);
      std::vector<Timestamp> starts;
      for (const auto& entry : fs::directory_iterator(lidar_dir)) {
        if (entry.path().extension() != ".pcd") continue;
        const Timestamp t = stamp_of(entry.path(), "scan's start");
        recorded.push_back({t + period, 0, t, l, 0, entry.path()});
        starts.push_back(t);
      }
      // A LiDAR records every sweep, one period after another, from the
      // start to the last that ends within the run: a missing scan would
      // silently leave the estimators without it.
      std::sort(starts.begin(), starts.end());
      const Timestamp duration = FromSeconds(scenario.duration_s);
      const auto expected = static_cast<std::size_t>(duration / period);
      for (std::size_t k = 0; k < expected; ++k) {
        const Timestamp want = static_cast<Timestamp>(k) * period;
        if (k >= starts.size() || starts[k] != want) {
          throw InputError(lidar_dir.string() + ": the recording lacks the scan starting at " + std::to_string(want) +
                           " ns (" + std::to_string(starts.size()) + " of " + std::to_string(expected) +
                           " scans at " + FormatNumber(lidar.rate_hz) + " Hz over " +
                           FormatNumber(scenario.duration_s) + " s)");
        }
      }
      if (starts.size() > expected) {
        throw InputError(lidar_dir.string() + ": " + std::to_string(starts.size()) + " scans, more than the " +
                         std::to_string(expected) + " a " + FormatNumber(lidar.rate_hz) + " Hz LiDAR gives in " +
                         FormatNumber(scenario.duration_s) + " s");
      }
    }
    for (std::size_t c = 0; c < scenario.sensors.cameras.size(); ++c) {
      const sensors::CameraConfig& camera = scenario.sensors.cameras[c];
      const auto latency = static_cast<Timestamp>(std::ceil(camera.LatencyS() * 1e9));
      std::vector<Timestamp> left_stamps;
      for (int eye = 0; eye < (camera.stereo ? 2 : 1); ++eye) {
        const std::string& name = eye == 0 ? camera.name : camera.right_name;
        const fs::path camera_dir = seed_dir / "sensors" / name;
        if (!fs::is_directory(camera_dir)) {
          throw InputError(run_dir + ": no recorded frames of " + name + " (" + camera_dir.string() + ")");
        }
        std::vector<Timestamp> stamps;
        for (const auto& entry : fs::directory_iterator(camera_dir)) {
          if (entry.path().extension() != ".png") continue;
          const Timestamp t = stamp_of(entry.path(), "frame's mid-exposure");
          recorded.push_back({t + latency, 1, t, c, eye, entry.path()});
          stamps.push_back(t);
        }
        // A stereo pair is recorded together (dropped frames drop both).
        std::sort(stamps.begin(), stamps.end());
        if (eye == 0) {
          left_stamps = stamps;
        } else if (stamps != left_stamps) {
          throw InputError(camera_dir.string() + ": " + std::to_string(stamps.size()) + " frames against " +
                           std::to_string(left_stamps.size()) + " of " + camera.name +
                           ", or at other times: a stereo pair's frames are recorded together");
        }
      }
    }
    std::sort(recorded.begin(), recorded.end(), [](const RecordedScan& a, const RecordedScan& b) {
      return std::tie(a.arrival, a.kind, a.lidar, a.eye) < std::tie(b.arrival, b.kind, b.lidar, b.eye);
    });
    std::optional<ThumbnailPicker> picker;
    if (i == 0 && !scenario.sensors.cameras.empty()) picker.emplace(scenario);
    EstimatorBank bank(scenario.estimators, run.context, run.imu.size(), SeedObserver(options, seeds[i]));
    std::size_t next_scan = 0;
    // Scans arriving after the last IMU sample count in the metrics but
    // reach no estimator, as live.
    const auto feed_scans_before = [&](Timestamp t, bool deliver) {
      for (; next_scan < recorded.size() && recorded[next_scan].arrival < t; ++next_scan) {
        const RecordedScan& r = recorded[next_scan];
        if (r.kind == 1) {
          const sensors::CameraConfig& camera = scenario.sensors.cameras[r.lidar];
          reports::PngImage png = reports::ReadPng(r.file);
          const int channels = camera.channels;
          if (png.width != camera.intrinsics.width || png.height != camera.intrinsics.height ||
              png.channels != channels) {
            throw InputError(r.file.string() + ": a " + std::to_string(png.width) + " x " +
                             std::to_string(png.height) + " image of " + std::to_string(png.channels) +
                             " channel(s); camera " + camera.name + " gives " +
                             std::to_string(camera.intrinsics.width) + " x " +
                             std::to_string(camera.intrinsics.height) + " of " + std::to_string(channels));
          }
          CameraFrame frame;
          frame.t = r.t_start;
          frame.sensor = r.eye == 0 ? camera.name : camera.right_name;
          frame.camera_index = r.eye;
          frame.width = png.width;
          frame.height = png.height;
          frame.channels = png.channels;
          frame.pixels = std::make_shared<const std::vector<std::uint8_t>>(std::move(png.pixels));
          if (r.eye == 0) {
            run.camera_frames.push_back({r.lidar, r.t_start, sensors::ComputeImageStats(frame)});
            if (picker && r.lidar == 0) picker->Offer(frame);
          }
          if (deliver) bank.AddImage(frame);
          continue;
        }
        reports::PcdScan pcd = reports::ReadPcd(r.file);
        pcd.scan.t_start = r.t_start;
        pcd.scan.sensor = scenario.sensors.lidars[r.lidar].name;
        run.lidar_scans.push_back({r.lidar, r.t_start, StatsOf(pcd, scenario.sensors.lidars[r.lidar])});
        if (deliver) bank.AddLidar(pcd.scan);
      }
    };
    for (const ImuSample& sample : run.imu) {
      feed_scans_before(sample.t, true);
      bank.AddImu(sample);
    }
    feed_scans_before(std::numeric_limits<Timestamp>::max(), false);
    run.estimates = bank.TakeTrajectories();
    run.diagnostics = bank.Diagnostics();
    run.timing = bank.Timing();
    run.engine_events = bank.EngineEvents();
    if (picker) run.thumbnails = picker->Take();
    runs.push_back(std::move(run));
  }
  scenario.seeds = static_cast<int>(seeds.size());
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  RunOptions out = options;
  out.record = false;
  return Evaluate(scenario, runs, out, wall_s);
}

}  // namespace gauntlet::harness
