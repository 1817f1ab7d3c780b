#include "camera_rig.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "gauntlet/core/error.h"
#include "gauntlet/reports/png.h"
#include "degradations.h"

namespace gauntlet::harness {

namespace fs = std::filesystem;

namespace {

// Thumbnails of the report's strip, px wide.
constexpr int kThumbnailWidth = 200;

bool Inside(Timestamp t, const std::vector<eval::Interval>& window) {
  return window.empty() || std::any_of(window.begin(), window.end(), [&](const eval::Interval& i) {
           return t >= i.from && t < i.to;
         });
}

}  // namespace

std::vector<Timestamp> FrameStamps(const sensors::CameraConfig& camera, double duration_s) {
  const Timestamp period = PeriodFromRate(camera.rate_hz);
  const auto latency = static_cast<Timestamp>(std::ceil(camera.LatencyS() * 1e9));
  std::vector<Timestamp> stamps;
  for (Timestamp t = period; t + latency <= FromSeconds(duration_s); t += period) stamps.push_back(t);
  return stamps;
}

ThumbnailPicker::ThumbnailPicker(const Scenario& scenario) {
  moments_.push_back({0, "start"});
  for (const auto& e : scenario.degradations) {
    moments_.push_back({FromSeconds(e.from_s), e.name + " starts"});
    if (e.to_s < scenario.duration_s) moments_.push_back({FromSeconds(e.to_s), e.name + " ends"});
  }
  std::stable_sort(moments_.begin(), moments_.end(), [](const Moment& a, const Moment& b) { return a.t < b.t; });
}

void ThumbnailPicker::Offer(const CameraFrame& frame) {
  if (next_ >= moments_.size() || frame.t < moments_[next_].t) return;
  // One frame may stand for several moments passed since the last one.
  std::string label;
  while (next_ < moments_.size() && moments_[next_].t <= frame.t) {
    label += (label.empty() ? "" : ", ") + moments_[next_].label;
    ++next_;
  }
  reports::PngImage image;
  image.width = frame.width;
  image.height = frame.height;
  image.channels = frame.channels;
  image.pixels = *frame.pixels;
  const reports::PngImage small = reports::Downscale(image, kThumbnailWidth);
  thumbnails_.push_back(
      {ToSeconds(frame.t), label, frame.sensor, reports::EncodePng(small.width, small.height, small.channels, small.pixels)});
}

struct CameraRigs::Rig {
  std::size_t index = 0;  // in scenario.sensors.cameras
  std::unique_ptr<sensors::Camera> camera;
  std::vector<int> moving_ids;
  std::vector<sensors::CameraMotionSample> motion;
  std::vector<Timestamp> stamps;  // every frame of the run
  std::size_t next = 0;           // next frame to capture
};

CameraRigs::CameraRigs(const Scenario& scenario, const sim::Simulation& sim, std::uint64_t seed,
                       fs::path staging, bool thumbnails)
    : scenario_(scenario), staging_(std::move(staging)) {
  for (std::size_t i = 0; i < scenario.sensors.cameras.size(); ++i) {
    const sensors::CameraConfig& config = scenario.sensors.cameras[i];
    auto rig = std::make_unique<Rig>();
    rig->index = i;
    rig->camera = std::make_unique<sensors::Camera>(config, sim.mjcf(), "base", sim.MountInBody(config.mount), seed);
    for (const auto& name : rig->camera->moving_bodies()) rig->moving_ids.push_back(sim.FindBody(name));
    rig->stamps = FrameStamps(config, scenario.duration_s);
    rigs_.push_back(std::move(rig));
  }
  if (thumbnails && !rigs_.empty()) picker_ = std::make_unique<ThumbnailPicker>(scenario);
}

CameraRigs::~CameraRigs() = default;

std::vector<reports::FrameThumbnail> CameraRigs::TakeThumbnails() {
  return picker_ ? picker_->Take() : std::vector<reports::FrameThumbnail>{};
}

void CameraRigs::Step(const sim::Simulation& sim, const GroundTruthState& truth, const sensors::Medium& medium,
                      std::vector<PendingFrame>& pending) {
  for (auto& rig_ptr : rigs_) {
    Rig& rig = *rig_ptr;
    sensors::CameraMotionSample sample;
    sample.t = truth.t;
    sample.X_WB = truth.X_WB;
    for (const int id : rig.moving_ids) sample.X_W_moving.push_back(sim.BodyPose(id));
    rig.motion.push_back(std::move(sample));
    const Timestamp span = rig.camera->half_span();
    while (rig.next < rig.stamps.size() && truth.t >= rig.stamps[rig.next] + span) {
      const Timestamp t_mid = rig.stamps[rig.next];
      const auto index = static_cast<std::int64_t>(rig.next);
      ++rig.next;
      const sensors::CameraConditions conditions = CameraConditionsAt(scenario_, ToSeconds(t_mid));
      sensors::CameraCapture capture = rig.camera->Capture(index, t_mid, rig.motion, medium, conditions);
      // Keep the samples the next frame's exposure may reach back to.
      if (rig.next < rig.stamps.size()) {
        const Timestamp keep_from = rig.stamps[rig.next] - span;
        const auto first = std::find_if(rig.motion.begin(), rig.motion.end(),
                                        [&](const sensors::CameraMotionSample& m) { return m.t > keep_from; });
        if (first != rig.motion.begin()) rig.motion.erase(rig.motion.begin(), first - 1);
      }
      if (capture.dropped) continue;
      const sensors::CameraConfig& config = rig.camera->config();
      records_.push_back({rig.index, t_mid, sensors::ComputeImageStats(capture.frames.front())});
      if (picker_ && rig.index == 0) picker_->Offer(capture.frames.front());
      if (!staging_.empty()) {
        const std::string stem = std::to_string(t_mid) + ".png";
        for (const CameraFrame& f : capture.frames) {
          reports::WritePng(staging_ / f.sensor / stem, f.width, f.height, f.channels, *f.pixels);
        }
        if (!capture.frozen) {
          reports::WriteDepthPng(staging_ / DepthStreamName(config.name) / stem, capture.width, capture.height,
                                 capture.depth_m);
        }
      }
      for (CameraFrame& f : capture.frames) pending.push_back({t_mid + span, std::move(f)});
    }
  }
}

std::vector<std::string> CameraMetricNames() {
  return {"camera_mean_intensity", "camera_contrast", "camera_corners", "camera_dropped_fraction"};
}

std::map<std::string, std::string> CameraMetricDefinitions() {
  return {
      {"camera_mean_intensity", "mean grey level (0-255) of the delivered left or mono frames stamped in the window"},
      {"camera_contrast", "RMS contrast: mean over those frames of the standard deviation of their grey levels (0-255)"},
      {"camera_corners",
       "mean number of Shi-Tomasi corners per frame (cv::goodFeaturesToTrack on the grey image smoothed with a "
       "1.5 px Gaussian: at most 1000, quality 0.01, 10 px apart, 3x3 blocks, minimum eigenvalue 1.5e-4)"},
      {"camera_dropped_fraction", "fraction of the frames due in the window (every camera) that were not delivered"},
  };
}

std::map<std::string, double> CameraMetrics(const Scenario& scenario, const std::vector<CameraFrameRecord>& frames,
                                            const std::vector<eval::Interval>& window) {
  double due = 0.0;
  for (const auto& camera : scenario.sensors.cameras) {
    for (const Timestamp t : FrameStamps(camera, scenario.duration_s)) due += Inside(t, window) ? 1.0 : 0.0;
  }
  // Summed in (stamp, camera) order, so a live run and its replay (which
  // meet the frames of several cameras in different orders) give the same bits.
  std::vector<const CameraFrameRecord*> chosen;
  for (const auto& f : frames) {
    if (Inside(f.t, window)) chosen.push_back(&f);
  }
  std::sort(chosen.begin(), chosen.end(), [](const CameraFrameRecord* a, const CameraFrameRecord* b) {
    return a->t != b->t ? a->t < b->t : a->camera < b->camera;
  });
  double count = 0.0, mean = 0.0, contrast = 0.0, corners = 0.0;
  for (const CameraFrameRecord* record : chosen) {
    const CameraFrameRecord& f = *record;
    count += 1.0;
    mean += f.stats.mean_intensity;
    contrast += f.stats.contrast;
    corners += f.stats.corners;
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto per_frame = [&](double sum) { return count > 0.0 ? sum / count : nan; };
  return {{"camera_mean_intensity", per_frame(mean)},
          {"camera_contrast", per_frame(contrast)},
          {"camera_corners", per_frame(corners)},
          {"camera_dropped_fraction", due > 0.0 ? std::max(0.0, 1.0 - count / due) : nan}};
}

}  // namespace gauntlet::harness
