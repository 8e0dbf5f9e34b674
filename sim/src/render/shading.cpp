#include "histvs_sim/render/shading.hpp"

#include "histvs/error.hpp"

namespace histvs::sim {

void Material::validate() const {
  if (!(std::isfinite(ks) && ks >= 0 && ks <= 1))
    detail::fail("The material's specular coefficient ks must be in [0, 1], got ", ks, ".");
  if (!(std::isfinite(shininess) && shininess > 0 && shininess <= 10000))
    detail::fail("The material's shininess must be in (0, 10000], got ", shininess, ".");
}

const char* toString(LightAttachment a) { return a == LightAttachment::camera ? "camera" : "world"; }

LightAttachment parseLightAttachment(const std::string& text) {
  if (text == "camera") return LightAttachment::camera;
  if (text == "world") return LightAttachment::world;
  detail::fail("Unknown light attachment '", text, "' (expected camera or world).");
}

void PointLight::validate() const {
  if (!position.allFinite())
    detail::fail("The point light's position must be finite, got (", position.x(), ", ", position.y(), ", ",
                 position.z(), ").");
  if (!(std::isfinite(intensity) && intensity >= 0 && intensity <= 1000))
    detail::fail("The point light's intensity must be in [0, 1000], got ", intensity, ".");
  if (!(std::isfinite(ambient) && ambient >= 0 && ambient <= 1))
    detail::fail("The point light's ambient term must be in [0, 1], got ", ambient, ".");
  if (!(std::isfinite(reference_distance_m) && reference_distance_m >= 0))
    detail::fail("The point light's reference distance must be >= 0 m (0: the desired distance), got ",
                 reference_distance_m, ".");
}

void ShadowDisc::validate() const {
  if (!centre.allFinite())
    detail::fail("The shadow disc's centre must be finite, got (", centre.x(), ", ", centre.y(), ", ", centre.z(),
                 ").");
  if (!(normal.allFinite() && normal.norm() > 0)) detail::fail("The shadow disc's normal must be a finite non-zero vector.");
  if (!(std::isfinite(radius_m) && radius_m > 0))
    detail::fail("The shadow disc's radius must be positive, got ", radius_m, " m.");
  if (start_iteration < 0) detail::fail("The shadow disc's start iteration must be >= 0, got ", start_iteration, ".");
}

void Illumination::validate() const {
  if (light) light->validate();
  if (material) material->validate();
  if (shadow) shadow->validate();
  if (!light && material) detail::fail("A material is given without a point light; it has nothing to reflect.");
  if (!light && shadow) detail::fail("A shadow disc is given without a point light; it has nothing to block.");
}

LightAt resolveLight(const PointLight& l, const Pose& frame_from_camera, const Pose& frame_from_world) {
  const double d = l.reference_distance_m > 0 ? l.reference_distance_m : 1.0;
  const Pose& from = l.attached == LightAttachment::camera ? frame_from_camera : frame_from_world;
  return {from * l.position, l.ambient, l.intensity * d * d};
}

}  // namespace histvs::sim
