#include "histvs_sim/plant/conditions.hpp"

#include <algorithm>

#include "histvs/error.hpp"

namespace histvs::sim {

namespace {

// Each condition sets one part of the perturbations (its `part`) and leaves
// the others alone, so that conditions on different parts compose; two on
// the same part would overwrite each other, and a combination refuses them.
struct Condition {
  const char* name;
  const char* part;
  const char* description;
  void (*apply)(Scenario&);
};

void exposure(Perturbations& p) {
  p.lighting = Lighting{};
  p.lighting.gain = 1.2;
  p.lighting.offset = -10;
  p.lighting.start_iteration = 10;
}

// A ring light at the camera centre; its reference distance left at 0 is
// the desired camera's distance ([ring-light], [falloff]), so the desired
// view's centre keeps its unlit brightness.
PointLight ringLight() {
  PointLight l;
  l.attached = LightAttachment::camera;
  l.ambient = 0.3;
  return l;
}

// A world light behind the desired camera's plane and to its right, and a
// disc between it and the scene that, from iteration 10, throws a shadow
// over a third of the view's half-height around a point right of the view
// centre. Sizes are the desired view's (Z, the half-width and half-height it
// sees on the plane), so the shadow looks alike on every scenario; the disc
// stays far outside the view ([cast-shadow]).
void shadow(Scenario& s) {
  const Scene& sc = s.scene;
  const double z = sc.distance_m, half_w = z * sc.camera.u0 / sc.camera.px, half_h = z * sc.camera.v0 / sc.camera.py;
  PointLight l;
  l.attached = LightAttachment::world;
  l.position = Eigen::Vector3d(1.5 * z, 0, -1.5 * z);
  l.ambient = 0.3;
  // E = 1 / cos(incidence) at the view centre: the unlit brightness there.
  l.reference_distance_m = l.position.norm();
  l.intensity = l.position.norm() / (1.5 * z);
  const Eigen::Vector3d target(0.3 * half_w, 0, 0);
  ShadowDisc d;
  d.centre = l.position + 0.6 * (target - l.position);
  d.normal = target - l.position;
  d.radius_m = 0.6 * 0.3 * half_h;
  d.start_iteration = 10;
  s.perturb.illumination = Illumination{l, std::nullopt, d};
}

const Condition kConditions[] = {
    {"nominal", "", "no perturbation", [](Scenario&) {}},
    {"occlusion", "occluder",
     "a textured occluder of 15% of the image slides in from the right edge from iteration 10 (6 px per "
     "iteration, whole from iteration 31) and stays: the paper's experiment 4",
     [](Scenario& s) { s.perturb.occluder = paperOccluder(); }},
    {"exposure", "lighting", "from iteration 10: a global exposure change, gain 1.2 and offset -10 grey levels",
     [](Scenario& s) { exposure(s.perturb); }},
    {"lighting", "lighting", "from iteration 10: gain 1.2, offset -10 grey levels and a 40-level gradient across the image",
     [](Scenario& s) {
       exposure(s.perturb);
       s.perturb.lighting.ramp = 40;
     }},
    {"noise", "noise", "Gaussian sensor noise of 4 grey levels on every frame",
     [](Scenario& s) {
       s.perturb.noise = SensorNoise{};
       s.perturb.noise.sigma = 4;
     }},
    {"ring-light", "light",
     "a point light at the camera centre (ambient 0.3, Lambertian, inverse-square), the desired image recorded "
     "under it: the shading moves with the camera",
     [](Scenario& s) { s.perturb.illumination = Illumination{ringLight(), std::nullopt, std::nullopt}; }},
    {"specular", "light",
     "the ring light on a glossy scene (Blinn-Phong, ks 0.2, shininess 40): a highlight that follows the camera",
     [](Scenario& s) { s.perturb.illumination = Illumination{ringLight(), Material{0.2, 40}, std::nullopt}; }},
    {"shadow", "light",
     "a world-fixed point light, and from iteration 10 the shadow of a disc held outside the view over part of "
     "the scene",
     shadow},
    {"blur", "motion", "motion blur: each frame averages 8 renders over an exposure of half a sampling period",
     [](Scenario& s) {
       s.perturb.blur = MotionBlur{};
       s.perturb.blur.exposure_s = 0.5 * s.loop.dt;
     }},
};

std::string knownNames() {
  std::string known;
  for (const Condition& c : kConditions) {
    if (!known.empty()) known += ", ";
    known += c.name;
  }
  return known;
}

const Condition& find(const std::string& name, const std::string& whole) {
  for (const Condition& c : kConditions)
    if (name == c.name) return c;
  if (name.empty()) detail::fail("Condition '", whole, "' has an empty part; join condition names with '+'.");
  detail::fail("Unknown condition '", name, "'", name == whole ? "" : " in '" + whole + "'",
               "; known conditions: ", knownNames(), ", or several joined with '+'.");
}

// The parts of `name` in the table's order, each checked.
std::vector<const Condition*> parts(const std::string& name) {
  std::vector<const Condition*> out;
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = name.find('+', begin);
    out.push_back(&find(name.substr(begin, end == std::string::npos ? std::string::npos : end - begin), name));
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  std::sort(out.begin(), out.end());  // the table's order: kConditions is one array
  for (std::size_t i = 1; i < out.size(); ++i) {
    const Condition& a = *out[i - 1];
    const Condition& b = *out[i];
    if (&a == &b) detail::fail("Condition '", name, "' names ", a.name, " twice.");
    if (out.size() > 1 && std::string(a.part).empty())
      detail::fail("Condition '", name, "' combines ", a.name, ", which is no perturbation, with others; drop it.");
    if (std::string(a.part) == b.part)
      detail::fail("Condition '", name, "' combines ", a.name, " and ", b.name, ", which both set the ", a.part,
                   "; keep one.");
  }
  return out;
}

}  // namespace

std::vector<std::string> conditionNames() {
  std::vector<std::string> out;
  for (const Condition& c : kConditions) out.push_back(c.name);
  return out;
}

std::vector<std::string> conditionPairs() {
  std::vector<std::string> out = conditionNames();
  for (const Condition& a : kConditions)
    for (const Condition& b : kConditions)
      if (&a < &b && *a.part && *b.part && std::string(a.part) != b.part)
        out.push_back(std::string(a.name) + "+" + b.name);
  return out;
}

std::string describeConditions() {
  std::string s;
  for (const Condition& c : kConditions) s += std::string("  ") + c.name + ": " + c.description + "\n";
  s += "  A+B (for example occlusion+lighting, noise+specular): both at once, when they perturb different parts "
       "(not exposure with lighting, nor two of ring-light, specular and shadow); pairs: every condition and every "
       "such pair\n";
  return s;
}

std::string canonicalCondition(const std::string& name) {
  std::string out;
  for (const Condition* c : parts(name)) {
    if (!out.empty()) out += "+";
    out += c->name;
  }
  return out;
}

std::vector<std::string> expandConditions(const std::vector<std::string>& names) {
  std::vector<std::string> out;
  for (const std::string& n : names)
    if (n == "pairs") {
      const std::vector<std::string> all = conditionPairs();
      out.insert(out.end(), all.begin(), all.end());
    } else {
      out.push_back(canonicalCondition(n));
    }
  return out;
}

void applyCondition(Scenario& s, const std::string& name) {
  const std::vector<const Condition*> ps = parts(name);
  s.perturb = Perturbations{};
  for (const Condition* c : ps) c->apply(s);
}

}  // namespace histvs::sim
