#include "histvs/camera.hpp"

#include <cmath>

#include "histvs/error.hpp"

namespace histvs {

void CameraParameters::validate() const {
  if (!(std::isfinite(px) && px > 0)) detail::fail("Camera focal length px must be finite and positive, got ", px, ".");
  if (!(std::isfinite(py) && py > 0)) detail::fail("Camera focal length py must be finite and positive, got ", py, ".");
  if (!std::isfinite(u0)) detail::fail("Camera principal point u0 must be finite, got ", u0, ".");
  if (!std::isfinite(v0)) detail::fail("Camera principal point v0 must be finite, got ", v0, ".");
}

}  // namespace histvs
