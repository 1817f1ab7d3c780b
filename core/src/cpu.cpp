#include "gauntlet/core/cpu.h"

#include <cstdlib>
#include <cstring>

namespace gauntlet {

bool CpuHasAvx512() {
#if defined(__x86_64__) && defined(__GNUC__)
  // libgcc's check includes the OS's support of the AVX-512 state (XGETBV).
  static const bool has = [] {
    const char* off = std::getenv("GAUNTLET_DISABLE_AVX512");
    if (off != nullptr && std::strcmp(off, "") != 0 && std::strcmp(off, "0") != 0) return false;
    return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
  }();
  return has;
#else
  return false;
#endif
}

}  // namespace gauntlet
