// The cameras in the run loop (internal to gauntlet_harness): each camera's
// physics samples, its frames captured when their exposure is complete,
// recorded as PNGs, measured for the image metrics, and picked for the HTML
// report's frame strip. Also the image metrics over a window, shared by live
// runs and replays.
#pragma once

#include <filesystem>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "gauntlet/core/messages.h"
#include "gauntlet/eval/metrics.h"
#include "gauntlet/harness/scenario.h"
#include "gauntlet/reports/run_report.h"
#include "gauntlet/sensors/camera.h"
#include "gauntlet/sensors/image_stats.h"
#include "gauntlet/sensors/medium.h"
#include "gauntlet/sim/simulation.h"

namespace gauntlet::harness {

// A delivered left (or mono) frame's measures.
struct CameraFrameRecord {
  std::size_t camera = 0;  // index in scenario.sensors.cameras
  Timestamp t = 0;         // mid-exposure stamp
  sensors::ImageStats stats;
};

// A frame waiting to reach the estimators at its arrival time (the end of
// its exposure and readout, when a driver publishes it).
struct PendingFrame {
  Timestamp arrival = 0;
  CameraFrame frame;
};

// Frame stamps of a camera: k · period for k ≥ 1 while the frame's delivery
// (stamp + latency) is within the run.
std::vector<Timestamp> FrameStamps(const sensors::CameraConfig& camera, double duration_s);

// Picks the frames of the report's strip: the first frame of the first
// camera at or after the run's start and each degradation's start and end.
class ThumbnailPicker {
 public:
  explicit ThumbnailPicker(const Scenario& scenario);
  // Offers a left frame of camera 0; keeps a thumbnail when it is the first
  // at or after a moment still open.
  void Offer(const CameraFrame& frame);
  std::vector<reports::FrameThumbnail> Take() { return std::move(thumbnails_); }

 private:
  struct Moment {
    Timestamp t;
    std::string label;
  };
  std::vector<Moment> moments_;  // by time
  std::size_t next_ = 0;
  std::vector<reports::FrameThumbnail> thumbnails_;
};

class CameraRigs {
 public:
  // `staging`: where frames are recorded ("" records nothing); `thumbnails`
  // picks the report's strip (the first seed).
  CameraRigs(const Scenario& scenario, const sim::Simulation& sim, std::uint64_t seed,
             std::filesystem::path staging, bool thumbnails);
  ~CameraRigs();
  bool empty() const { return rigs_.empty(); }

  // Adds the physics sample at truth.t; captures every frame whose exposure
  // ended, into `pending` (stereo: left then right).
  void Step(const sim::Simulation& sim, const GroundTruthState& truth, const sensors::Medium& medium,
            std::vector<PendingFrame>& pending);

  std::vector<CameraFrameRecord> TakeRecords() { return std::move(records_); }
  std::vector<reports::FrameThumbnail> TakeThumbnails();

 private:
  struct Rig;
  const Scenario& scenario_;
  std::filesystem::path staging_;
  std::vector<std::unique_ptr<Rig>> rigs_;
  std::vector<CameraFrameRecord> records_;
  std::unique_ptr<ThumbnailPicker> picker_;
};

// The image metrics' names and definitions.
std::vector<std::string> CameraMetricNames();
std::map<std::string, std::string> CameraMetricDefinitions();

// Image metrics over the frames stamped inside `window` (all when empty),
// every camera's left frames together: mean grey level, RMS contrast and
// Shi-Tomasi corners per delivered frame, and the fraction of the frames due
// in the window that were not delivered. NaN when none is due.
std::map<std::string, double> CameraMetrics(const Scenario& scenario, const std::vector<CameraFrameRecord>& frames,
                                            const std::vector<eval::Interval>& window);

}  // namespace gauntlet::harness
