#include "histvs_kernels/orientation_pass.hpp"
namespace histvs::kernels {
void orientationPass(const OrientationPassInput& in, double* table) { orientationPassScalar(in, table); }
}
