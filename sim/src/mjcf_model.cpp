#include "gauntlet/sim/mjcf_model.h"

#include <algorithm>
#include <array>
#include <cstdlib>
#include <mutex>

#include <mujoco/mujoco.h>

#include "gauntlet/core/error.h"

namespace gauntlet::sim {
namespace {

// MuJoCo draws builtin texture marks with the process-wide rand(): loads are
// serialised so that seeding it gives every load the same textures.
std::mutex& LoadMutex() {
  static std::mutex mutex;
  return mutex;
}

}  // namespace

void MjModelDeleter::operator()(mjModel_* model) const { mj_deleteModel(model); }
void MjDataDeleter::operator()(mjData_* data) const { mj_deleteData(data); }

MjModelPtr LoadMjcf(const std::string& xml, const std::string& what) {
  mjVFS vfs;
  mj_defaultVFS(&vfs);
  const std::string vfs_name = "gauntlet_model.xml";
  if (mj_makeEmptyFileVFS(&vfs, vfs_name.c_str(), static_cast<int>(xml.size())) != 0) {
    mj_deleteVFS(&vfs);
    throw RunError("cannot allocate the model in MuJoCo's virtual file system");
  }
  const int file_index = mj_findFileVFS(&vfs, vfs_name.c_str());
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs.filedata[file_index]));
  std::array<char, 1000> error{};
  mjModel* model = nullptr;
  {
    // Seeded under the lock: every load of a world gets the same textures,
    // whatever was loaded before and on whichever thread.
    std::lock_guard<std::mutex> lock(LoadMutex());
    std::srand(0);
    model = mj_loadXML(vfs_name.c_str(), &vfs, error.data(), static_cast<int>(error.size()));
  }
  mj_deleteVFS(&vfs);
  if (model == nullptr) throw RunError("MuJoCo rejected the model of " + what + ": " + error.data());
  MjModelPtr owned(model);
  if (error[0] != '\0') {
    throw RunError("MuJoCo warning while loading the model of " + what + ": " + error.data());
  }
  return owned;
}

MjDataPtr MakeData(const mjModel_* model) { return MjDataPtr(mj_makeData(model)); }

}  // namespace gauntlet::sim
