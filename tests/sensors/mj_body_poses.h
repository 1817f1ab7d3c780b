// Test and benchmark helper: the poses in W of MuJoCo bodies in an mjData,
// in the order of `bodies` (as RayScene::SetMotion takes them).
#pragma once

#include <vector>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "gauntlet/core/frames.h"

namespace gauntlet {

inline std::vector<Pose> BodyPoses(const mjData* d, const std::vector<int>& bodies) {
  std::vector<Pose> poses;
  for (int b : bodies) {
    const Eigen::Quaterniond q(d->xquat[4 * b], d->xquat[4 * b + 1], d->xquat[4 * b + 2], d->xquat[4 * b + 3]);
    poses.push_back(MakePose(q.normalized(), Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2])));
  }
  return poses;
}

}  // namespace gauntlet
