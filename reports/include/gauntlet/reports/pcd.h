// LiDAR scans recorded as binary PCD files (PCL's format, version 0.7),
// sensors/<lidar>/<t_start_ns>.pcd, that `gauntlet replay` feeds back to an
// estimator. Fields (DESIGN §6), in this order:
//   x y z      float32  m, sensor frame at each point's fire time
//   intensity  float32  0-255
//   t          float32  s from the scan start
//   ring       uint16   beam index
//   return     uint8    0 = strongest or first return
//   label      uint8    0 hard target, 1 medium return, 2 sensor cover:
//                       ground truth for evaluation, never given to an estimator
// The header's VIEWPOINT is the identity (points stay in the sensor frame).
#pragma once

#include <cstdint>
#include <filesystem>
#include <vector>

#include "gauntlet/core/messages.h"

namespace gauntlet::reports {

// A scan with the ground-truth label of each point.
struct PcdScan {
  LidarScan scan;                    // t_start and sensor are not stored in the file
  std::vector<std::uint8_t> labels;  // one per point
};

// Writes the points and labels (same count) to `path` atomically
// (path.tmp, then renamed). Byte-identical output for identical input.
// Throws RunError when the file cannot be written or the counts differ.
void WritePcd(const std::filesystem::path& path, const LidarScan& scan,
              const std::vector<std::uint8_t>& labels);

// Reads a PCD file written by WritePcd, or any binary PCD with at least
// x y z as float32 (intensity, t, ring, return, label read when present and
// of the same types; otherwise 0). Throws InputError "file: field = value:
// rule" for a malformed header or a truncated body.
PcdScan ReadPcd(const std::filesystem::path& path);

}  // namespace gauntlet::reports
