#pragma once
// Light that the renderers compute rather than paint on the image: a point
// light fixed to the camera (a ring light around the lens) or to the world,
// Lambertian and Blinn-Phong shading with inverse-square falloff, and the
// shadow of a disc held between the light and the scene (docs/lighting.md).
//
// A grey level is I = albedo (a + (1 - a) V E max(0, n.l)) + 255 ks V E
// max(0, n.h)^s ([blinn-phong]), with E = intensity (d_ref / r)^2 the
// irradiance of a light at distance r ([falloff]) and V = 0 where something
// stands between the point and the light ([cast-shadow]), else 1.
#include <Eigen/Core>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include "histvs/pose.hpp"

namespace histvs::sim {

// Per surface: its albedo is its texture; ks in [0, 1] weighs the specular
// lobe, shininess s > 0 narrows it.
struct Material {
  double ks = 0;
  double shininess = 1;
  void validate() const;
};

enum class LightAttachment {
  camera,  // moves with the camera: a ring light ([ring-light])
  world,   // fixed in the scene
};

const char* toString(LightAttachment a);
// "camera" or "world"; throws InvalidArgument naming the text.
LightAttachment parseLightAttachment(const std::string& text);

struct PointLight {
  LightAttachment attached = LightAttachment::camera;
  Eigen::Vector3d position{0, 0, 0};  // metres, in the camera frame or the world (scene) frame
  double intensity = 1;               // E at distance d_ref, relative to the unlit albedo
  double ambient = 0.3;               // 0..1: the part that no direct light reaches
  // d_ref in metres ([falloff]); 0: for a light the plant is given (its
  // Perturbations) the desired camera's distance to the scene's origin, so
  // that the desired view keeps the unlit image's brightness where it faces
  // the light; 1 m for a renderer's or a scene file's own light.
  double reference_distance_m = 0;
  void validate() const;
};

// A disc of `radius_m` centred at `centre` with unit normal `normal` (world
// frame) that blocks the point light from `start_iteration` on. The
// renderers draw its shadow, not the disc: it is held outside the view.
struct ShadowDisc {
  Eigen::Vector3d centre{0, 0, 0};
  Eigen::Vector3d normal{0, 0, 1};
  double radius_m = 0;
  int start_iteration = 0;
  void validate() const;
};

// What a renderer is lit by beyond its scene's own light: a point light in
// place of the scene's, a material in place of every surface's, and a
// shadow caster. Empty: the scene as described.
struct Illumination {
  std::optional<PointLight> light;
  std::optional<Material> material;
  std::optional<ShadowDisc> shadow;
  bool any() const { return light || material || shadow; }
  // Throws InvalidArgument naming the bad value; a material or a shadow
  // without a light is refused (there is nothing to reflect or to block).
  void validate() const;
};

// A point light resolved for one frame: its position in the frame the
// shading is computed in, and E r^2 = intensity d_ref^2.
struct LightAt {
  Eigen::Vector3d position;
  double ambient;
  double power;  // intensity d_ref^2, so that E = power / r^2
};

LightAt resolveLight(const PointLight& l, const Pose& frame_from_camera, const Pose& frame_from_world);

// The terms of [blinn-phong] at point p with unit normal n (on the side
// the viewer sees), seen from `eye`: I = albedo * diffuse + specular.
struct Shade {
  double diffuse = 1;
  double specular = 0;
};

inline Shade shade(const LightAt& l, const Material& m, const Eigen::Vector3d& p, const Eigen::Vector3d& n,
                   const Eigen::Vector3d& eye, bool lit) {
  const Eigen::Vector3d to_light = l.position - p;
  const double r2 = to_light.squaredNorm();
  const double cos_l = r2 > 0 ? n.dot(to_light) / std::sqrt(r2) : 0;
  if (!lit || !(cos_l > 0)) return {l.ambient, 0};
  const double e = l.power / r2;
  Shade s{l.ambient + (1 - l.ambient) * e * cos_l, 0};
  if (m.ks > 0) {
    const Eigen::Vector3d half = to_light.normalized() + (eye - p).normalized();
    const double hn = half.squaredNorm() > 0 ? std::max(0.0, n.dot(half) / half.norm()) : 0;
    s.specular = 255 * m.ks * e * (hn > 0 ? std::exp(m.shininess * std::log(hn)) : 0.0);
  }
  return s;
}

// Whether the segment from p to the light crosses the disc ([cast-shadow]).
// All three in the same frame.
inline bool discBlocks(const Eigen::Vector3d& centre, const Eigen::Vector3d& normal, double radius,
                       const Eigen::Vector3d& p, const Eigen::Vector3d& light) {
  const Eigen::Vector3d seg = light - p;
  const double denom = normal.dot(seg);
  if (denom == 0) return false;
  const double t = normal.dot(centre - p) / denom;
  if (!(t > 0 && t < 1)) return false;
  return (p + t * seg - centre).squaredNorm() < radius * radius;
}

}  // namespace histvs::sim
