#pragma once
// A depth map measured by a depth camera beside the colour (or grey) camera,
// as an RGB-D sensor's two cameras are, re-projected into the colour camera
// so that it gives the depth of each pixel of the colour image
// (docs/replay.md [depth-registration]). The depth modes (depth_mode.hpp)
// need the map in the image's own pixels.
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/image_view.hpp"
#include "histvs/pose.hpp"

namespace histvs {

// Each measured depth pixel (positive and finite) is lifted to its 3-D
// point in the depth camera, moved by colour_M_depth (the depth camera's
// frame in the colour camera's frame) and projected with colour_camera onto
// the pixels whose centres lie within 0.75 px of where it lands along each
// axis, the nearest point winning each pixel (so a surface nearer than its
// neighbour may grow by a pixel at its silhouette, and one the move
// magnifies up to 1.5 times keeps no cracks). Pixels no point reaches are 0
// (not measured: what the depth camera could not see), which the depth
// modes fill or treat as seeing nothing (docs/derivation.md [depth-holes]). `out` is width * height floats, dense. Throws
// InvalidArgument on a bad camera, size or pose, or a NaN or negative depth
// (naming the pixel).
void registerDepthMap(const DepthView& depth, const CameraParameters& depth_camera, const Pose& colour_M_depth,
                      const CameraParameters& colour_camera, int width, int height, std::vector<float>& out);

}  // namespace histvs
