// A room ray-cast analytically for the visual odometry's tests and
// benchmarks: five textured planes seen by a rectified pinhole stereo pair
// (640 × 480, f = 415.7 px, 12 cm baseline, as the stereo_640x480 preset).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "gauntlet/core/frames.h"
#include "gauntlet/estimator/visual/stereo_visual_odometry.h"

namespace gauntlet::estimator::visual::testing::raycast_room {

constexpr int kWidth = 640, kHeight = 480;
constexpr double kF = 415.7, kBaseline = 0.12;

inline StereoRig Rig() {
  StereoRig rig;
  rig.width = kWidth;
  rig.height = kHeight;
  rig.fx = rig.fy = kF;
  rig.cx = 0.5 * kWidth;
  rig.cy = 0.5 * kHeight;
  rig.baseline_m = kBaseline;
  return rig;
}

// Smooth value noise in [−1, 1]: a hashed lattice, bilinear between nodes.
inline double Lattice(int i, int j) {
  std::uint32_t h = static_cast<std::uint32_t>(i) * 374761393u + static_cast<std::uint32_t>(j) * 668265263u;
  h = (h ^ (h >> 13)) * 1274126177u;
  h ^= h >> 16;
  return static_cast<double>(h & 0xffff) / 32767.5 - 1.0;
}
inline double Noise(double a, double b) {
  const double fa = std::floor(a), fb = std::floor(b);
  const int i = static_cast<int>(fa), j = static_cast<int>(fb);
  const double s = a - fa, t = b - fb;
  const double ss = s * s * (3 - 2 * s), tt = t * t * (3 - 2 * t);
  return (1 - ss) * (1 - tt) * Lattice(i, j) + ss * (1 - tt) * Lattice(i + 1, j) + (1 - ss) * tt * Lattice(i, j + 1) +
         ss * tt * Lattice(i + 1, j + 1);
}

// A 6 m × 2.5 m × 7 m room in the keyframe camera's axes (x right, y down,
// z forward): floor at y = 1, ceiling at y = −1.5, walls at x = ±3 and
// z = 6 (and z = −1 behind). Each plane is textured by value noise on its
// own two coordinates at 12 cm and 4 cm. `gain` scales the grey levels (an
// exposure change).
inline std::vector<std::uint8_t> Render(const Pose& T_RC, double gain = 1.0, bool textured = true) {
  std::vector<std::uint8_t> im(static_cast<std::size_t>(kWidth * kHeight));
  const Eigen::Matrix3d R = T_RC.linear();
  const Eigen::Vector3d o = T_RC.translation();
  struct Plane { int axis; double at; };
  const Plane planes[] = {{1, 1.0}, {1, -1.5}, {0, -3.0}, {0, 3.0}, {2, 6.0}, {2, -1.0}};
  for (int v = 0; v < kHeight; ++v) {
    for (int u = 0; u < kWidth; ++u) {
      const Eigen::Vector3d d = R * Eigen::Vector3d((u - 0.5 * kWidth) / kF, (v - 0.5 * kHeight) / kF, 1.0);
      double best = std::numeric_limits<double>::infinity();
      int axis = 0;
      for (const Plane& p : planes) {
        if (std::abs(d(p.axis)) < 1e-12) continue;
        const double t = (p.at - o(p.axis)) / d(p.axis);
        if (t > 1e-6 && t < best) {
          best = t;
          axis = p.axis;
        }
      }
      const Eigen::Vector3d x = o + best * d;
      const double a = x((axis + 1) % 3), b = x((axis + 2) % 3);
      const double value = textured ? 128.0 + 55.0 * Noise(a / 0.12, b / 0.12) + 35.0 * Noise(a / 0.04 + 17.0, b / 0.04)
                                    : 128.0;
      im[static_cast<std::size_t>(v * kWidth + u)] =
          static_cast<std::uint8_t>(std::clamp(std::lround(gain * value), 0L, 255L));
    }
  }
  return im;
}

struct Pair {
  std::vector<std::uint8_t> left, right;
};
inline Pair RenderPair(const Pose& T_RC, double gain = 1.0, bool textured = true) {
  const Pose right = T_RC * MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(kBaseline, 0, 0));
  return {Render(T_RC, gain, textured), Render(right, gain, textured)};
}

}  // namespace gauntlet::estimator::visual::testing::raycast_room
