// What the CPU Gauntlet runs on can do, for the hot loops that carry an
// AVX-512 kernel beside their portable code (the kernels give the same bits).
#pragma once

namespace gauntlet {

// AVX-512 F and DQ, with the OS's support of their register state; false
// off x86-64, and where the environment sets GAUNTLET_DISABLE_AVX512 (to
// anything but 0), which runs the portable code on any CPU. Checked once.
bool CpuHasAvx512();

}  // namespace gauntlet
