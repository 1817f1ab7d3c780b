// A ray-cast LiDAR (DESIGN §3): Embree rays into the MuJoCo scene, each with
// its own fire time and cast from the sensor pose interpolated at that time
// (real motion distortion); return power ρ cos θ / R² with per-material
// reflectivity, two-way transmittance through the shared medium and soft
// returns from it (Hahner et al. 2021), receiver noise and detection
// threshold, range noise, and sensor-side occlusion (covers, dirt,
// blackout, dropouts). Points come out as a driver delivers them: sensor
// frame at each point's fire time, time offset in the scan, ring, intensity
// and return index.
//
// Determinism: every random draw is a counter-based value keyed by (seed,
// sensor name, stream) and indexed by (scan, ray, return), so a scan is the
// same whatever the thread count, and adding a sensor changes nothing here.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "gauntlet/core/frames.h"
#include "gauntlet/core/messages.h"
#include "gauntlet/core/time.h"
#include "gauntlet/sensors/lidar_config.h"
#include "gauntlet/sensors/medium.h"

namespace gauntlet::sensors {

// Ground-truth origin of each point; never reaches an estimator (DESIGN §6).
enum class ReturnLabel : std::uint8_t {
  kHardTarget = 0,
  kMedium = 1,       // soft return from smoke, fog or dust
  kSensorCover = 2,  // a cover over the aperture
};

// A sector of the sensor's field of view, in the sensor frame (degrees).
// Azimuth runs counter-clockwise from az_from_deg to az_to_deg and may wrap
// (from 135 to -135 is the rear quarter); elevation from el_from to el_to.
struct LidarSector {
  double az_from_deg = -180.0;
  double az_to_deg = 180.0;
  double el_from_deg = -90.0;
  double el_to_deg = 90.0;

  bool Contains(double az_deg, double el_deg) const;
};

// Sensor-side occlusion at one instant.
struct LidarOcclusion {
  struct Cover {
    LidarSector sector;
    double range_m = 0.0;       // m from the optical centre; below min range: no return
    double reflectivity = 0.8;  // of the cover's inner face
  };
  struct Dirt {
    LidarSector sector;
    double transmission = 1.0;  // one-way, of the window in the sector (0-1)
  };
  std::vector<Cover> covers;  // the nearest cover over a ray ends it
  std::vector<Dirt> dirt;
  double dropout_probability = 0.0;  // on top of the config's; 1 = blacked out
};

// Sensor-side occlusion over time: each entry applies over [from, to).
// A scan takes the occlusion of each block of rays at the block's time, so
// an event shorter than a scan still covers the rays fired during it.
struct LidarOcclusionSchedule {
  struct Entry {
    Timestamp from = 0;  // ns
    Timestamp to = 0;    // ns
    LidarOcclusion occlusion;
  };
  std::vector<Entry> entries;

  LidarOcclusionSchedule() = default;
  // One occlusion at all times.
  // Implicit, so a fixed occlusion can be passed where a schedule is taken.
  LidarOcclusionSchedule(LidarOcclusion always);
  // The entries active at t merged: covers and dirt together, dropout
  // probabilities combined as independent losses.
  LidarOcclusion At(Timestamp t) const;
};

// The platform's motion at one physics step: the body pose and the poses of
// the moving bodies (Lidar::moving_bodies(), same order).
struct LidarMotionSample {
  Timestamp t = 0;
  Pose X_WB = Pose::Identity();
  std::vector<Pose> X_W_moving;
};

// Counts of one scan, for the sensor metrics.
struct LidarScanStats {
  std::int64_t rays = 0;
  std::int64_t hard_returns = 0;    // rays with a hard-target return
  std::int64_t medium_returns = 0;  // rays with a medium return
  std::int64_t cover_returns = 0;   // rays returned by a cover
  std::int64_t medium_rays = 0;     // rays whose path (to the target or the maximum range) crosses a
                                    // medium volume (a dropped ray or one a cover ends does not count)
  double intensity_sum = 0.0;       // over all points
  std::int64_t points = 0;
};

// The geometry behind one hard-target return, noise-free: what the
// reference alignment risk of a scan is computed from (evaluation only).
// Medium and cover returns carry a zero normal.
struct PointTruth {
  float range_m = 0.0f;                   // m along the point's ray, without range noise
  float normal_S[3] = {0.0f, 0.0f, 0.0f};  // unit surface normal, sensor frame at fire time, facing the sensor
};

// A scan with what only evaluation may see.
struct LabeledScan {
  LidarScan scan;
  std::vector<ReturnLabel> labels;  // one per point
  std::vector<PointTruth> truth;    // one per point
  LidarScanStats stats;
};

class Lidar {
 public:
  Lidar(const Lidar&) = delete;
  Lidar& operator=(const Lidar&) = delete;

  // Builds the sensor in the world of `mjcf` (the full composed model,
  // Simulation::mjcf()) mounted at X_BS on the body named `body` (whose
  // geoms it does not see). `threads` casts in parallel (0: all cores); the
  // output does not depend on it. Throws InputError for an invalid config,
  // RunError when the model or the ray scene cannot be built.
  Lidar(const LidarConfig& config, const std::string& mjcf, const std::string& body,
        const Pose& X_BS, std::uint64_t seed, int threads = 0);
  ~Lidar();

  const LidarConfig& config() const;
  // Scan period, ns.
  Timestamp period() const;
  // Names of the bodies, other than the mount body, whose poses a scan needs.
  const std::vector<std::string>& moving_bodies() const;

  // Casts scan `index` over [t_start, t_start + period()). `motion` holds
  // the physics samples covering it, ordered in time, the first at or before
  // t_start and the last at or after the end (RunError otherwise). Not
  // const: the moving bodies of the ray scene are set for the scan.
  LabeledScan Scan(std::int64_t index, Timestamp t_start,
                   const std::vector<LidarMotionSample>& motion, const Medium& medium,
                   const LidarOcclusionSchedule& occlusion);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gauntlet::sensors
