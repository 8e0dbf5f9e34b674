#pragma once
// Scene descriptions the studies use: a textured plane with a solid object
// standing on it (the non-planar counterpart of the paper's scene), and a
// sinusoidal relief whose amplitude and spatial frequency a depth study
// sweeps.
//
// Both put the plane z = 0 of the world centred on the origin, like
// PlanarScene, so a camera at cMo = (0, 0, Z) with no rotation looks at it
// from distance Z; what stands out of the plane stands towards that camera
// (negative world z).
#include <Eigen/Core>

#include "histvs_sim/raycast/scene_description.hpp"

namespace histvs::sim {

// The Klimt image when visp-images-data is installed, else the procedural
// texture; mapped by uv.
TextureSpec defaultTextureSpec();

enum class ObjectShape { box, sphere };

struct PlaneWithObjectOptions {
  ObjectShape shape = ObjectShape::box;
  double plane_width_m = 1.44;
  double plane_height_m = 1.032;
  double object_size_m = 0.25;               // box edge or sphere diameter
  Eigen::Vector2d object_position_m{0, 0};  // where it stands on the plane
  TextureSpec plane_texture = defaultTextureSpec();
  // Triplanar so that every face is textured at the same scale.
  TextureSpec object_texture{TextureKind::procedural, {}, 2, 640, 480, TextureMapping::triplanar, 0.25};
};

// Surface 0 (id 0) is the plane, surface 1 (id 1) the object.
SceneDescription planeWithObject(const PlaneWithObjectOptions& options = {});

// A table seen from above for the look-at draws (docs/basin.md): a 2 x 1.5 m
// top (the default texture, id 0) in the plane z = 0 with an 8 cm box (id 1)
// and an 8 cm ball (id 2) standing on it, over a 6 x 4.5 m floor 0.4 m below
// it (a procedural texture, id 3), so that a view past the top's edge sees
// texture at another depth rather than nothing.
SceneDescription table();

struct ReliefOptions {
  double width_m = 1.44;
  double height_m = 1.032;
  int cells_per_wavelength = 32;
  TextureSpec texture = defaultTextureSpec();
};

// One heightfield z = a sin(2 pi f x) sin(2 pi f y), id 0; its mean plane is
// z = 0, so the paper's constant depth is the camera's distance to it.
SceneDescription relief(double amplitude_m, double frequency_per_m, const ReliefOptions& options = {});

}  // namespace histvs::sim
