#pragma once
#include "histvs/names.hpp"

namespace histvs {

// Which kernels a feature runs: the hand-vectorised ones (the default,
// dispatched at run time to the best instruction set the CPU has) or the
// scalar double-precision references they are tested against.
enum class Implementation : int { scalar, simd };

}  // namespace histvs
