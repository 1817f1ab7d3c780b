// Loading MJCF text into a MuJoCo model, for the modules that need their own
// copy of the world (sensors build ray scenes and renderers from the full
// composed model, Simulation::mjcf()). MuJoCo's types are only declared
// here; a user includes <mujoco/mujoco.h> privately to read the model.
#pragma once

#include <memory>
#include <string>

struct mjModel_;
struct mjData_;

namespace gauntlet::sim {

struct MjModelDeleter {
  void operator()(mjModel_* model) const;
};
struct MjDataDeleter {
  void operator()(mjData_* data) const;
};
using MjModelPtr = std::unique_ptr<mjModel_, MjModelDeleter>;
using MjDataPtr = std::unique_ptr<mjData_, MjDataDeleter>;

// Loads MJCF text through MuJoCo's virtual file system (nothing is written
// to disk). Loads are serialised and MuJoCo's rand() seeded under the lock,
// so builtin textures are the same on every load. Throws RunError with
// `what` and MuJoCo's message when the model is rejected or loads with a
// warning.
MjModelPtr LoadMjcf(const std::string& xml, const std::string& what);

// A fresh mjData for the model.
MjDataPtr MakeData(const mjModel_* model);

}  // namespace gauntlet::sim
