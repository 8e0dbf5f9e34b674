#include "histvs_sim/scenarios/scenario.hpp"

#include <cmath>

#include "histvs/error.hpp"
#include "histvs_sim/raycast/scene_presets.hpp"

namespace histvs::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;

Vector6d offset(double tx, double ty, double tz, double rx_deg, double ry_deg, double rz_deg) {
  Vector6d r;
  r << tx, ty, tz, rx_deg * kDeg, ry_deg * kDeg, rz_deg * kDeg;
  return r;
}

// The paper's set-up: 320 x 240, about 45 deg horizontal field of view
// (2 atan(160 / 386) = 45.1 deg), 5 x 5 windows, 16 bins, LM with
// lambda = 25 (lambda dt = 1), mu = 1e-3. The method is histvs's default
// (kDefaultMethod: intensity and orientation histograms on cos^2 windows,
// kernel-gradient Jacobian, bin residuals, then the photometric finish):
// the paper's own choices (Gaussian cells, spline form, rho law, its gain)
// converge from about 5 in 8 offsets near these (docs/presets.md) and stay
// one option away: --method paper.
Scenario paperBase() {
  Scenario s;
  s.scene.camera = {386.0, 386.0, 160.0, 120.0};
  s.method = method(kDefaultMethod);
  return s;
}

Scenario paper4dof() {
  Scenario s = paperBase();
  s.name = "paper-4dof";
  s.description = "Paper experiment 1: 4-DoF offset (1, -1, -2.5 cm, 0, 0, 10 deg), plane 0.2 m away";
  // The plane spans 0.36 x 0.258 m: at 0.2 m the view covers 0.166 x 0.124 m,
  // and the offset never uncovers its edge.
  s.scene.plane_width_m = 0.36;
  s.scene.plane_height_m = 0.258;
  s.scene.distance_m = s.scene.constant_z = 0.2;
  s.init = offset(0.01, -0.01, -0.025, 0, 0, 10);
  return s;
}

Scenario paper6dof() {
  Scenario s = paperBase();
  s.name = "paper-6dof";
  s.description = "Paper experiment 2: 6-DoF offset (-2, 16, 6 cm, 16, 1, 0 deg), plane 0.8 m away";
  s.scene.plane_width_m = 1.44;
  s.scene.plane_height_m = 1.032;
  s.scene.distance_m = s.scene.constant_z = 0.8;
  s.init = offset(-0.02, 0.16, 0.06, 16, 1, 0);
  return s;
}

// ViSP's example/direct-visual-servoing/photometricVisualServoing.cpp: the
// Klimt image on a 0.6 x 0.43 m plane, desired camera 1 m above it, initial
// cMo = (0, 0, 1.2 m, theta-u 15, -5, 20 deg), Z = 1, the photometric
// feature with the interaction at the desired image, LM with lambda = 30 and
// mu = 0.01, then mu = 1e-4 from iteration 90 on: the photometric method.
Scenario vispPhotometric() {
  Scenario s;
  s.name = "visp-photometric";
  s.description = "ViSP's photometricVisualServoing example with the photometric baseline";
  s.scene.camera = {870.0, 870.0, 160.0, 120.0};
  s.scene.plane_width_m = 0.6;
  s.scene.plane_height_m = 0.43;
  s.scene.distance_m = 1.0;
  s.scene.constant_z = 1.0;
  const Pose cdMo = poseFromVector(offset(0, 0, 1.0, 0, 0, 0));
  const Pose cMo = poseFromVector(offset(0, 0, 1.2, 15, -5, 20));
  s.init = vectorFromPose(cdMo * cMo.inverse());
  s.method = method("photometric");
  return s;
}

// Beyond the paper (docs/interaction.md): histvs's default method on the
// paper-6dof scene from an offset where photometric servoing alone fails.
Scenario wide6dof() {
  Scenario s = paper6dof();
  s.name = "wide-6dof";
  s.description = "Wide 6-DoF offset (-10, 12, 5 cm, 12, -8, 5 deg): the kernel method with a photometric finish";
  s.init = offset(-0.10, 0.12, 0.05, 12, -8, 5);
  return s;
}

// Paper experiment 3 (Fig. 7) in the ray caster: a box standing 15 cm out
// of the paper-6dof plane, 0.8 m away, so the view's depth runs from 0.65
// to 0.8 m while the features keep the paper's one constant Z = 0.8 m.
// The paper's offset: (-1, 0, -10 cm, 0, 0, -19 deg).
Scenario paperNonplanar() {
  Scenario s = paperBase();
  s.name = "paper-nonplanar";
  s.description = "Paper experiment 3: a box 15 cm high on the plane 0.8 m away, constant Z, offset (-1, 0, -10 cm, 0, 0, -19 deg)";
  PlaneWithObjectOptions o;
  o.object_size_m = 0.15;
  o.object_position_m = {0.06, -0.04};
  s.scene.raycast_scene = std::make_shared<const RaycastScene>(planeWithObject(o));
  s.scene.scene_name = "plane with a 15 cm box";
  s.scene.plane_width_m = o.plane_width_m;
  s.scene.plane_height_m = o.plane_height_m;
  s.scene.distance_m = s.scene.constant_z = 0.8;
  s.init = offset(-0.01, 0, -0.10, 0, 0, -19);
  return s;
}

// The look-at draws' scenes (docs/basin.md, study compare --draws-kind
// look-at): the paper's camera 0.6 m before the scene, as the learned
// servos' benchmark puts it. A draw may stand 0.6 m aside and look at a
// point 0.32 m from the centre: the 2 x 1.5 m plane keeps 90% of such views
// more than 90% textured, where the paper-6dof plane keeps 70%.
Scenario lookAtPlane() {
  Scenario s = paperBase();
  s.name = "look-at-plane";
  s.description = "The look-at draws' plane: a 2 x 1.5 m Klimt plane 0.6 m away";
  s.scene.plane_width_m = 2.0;
  s.scene.plane_height_m = 1.5;
  s.scene.distance_m = s.scene.constant_z = 0.6;
  s.init = offset(0.06, -0.05, 0.04, 6, 8, 15);
  return s;
}

// The same in the ray caster: a table top with a box and a ball on it over
// a floor 0.4 m farther (raycast/scene_presets.hpp, table()); the features
// keep one constant depth, 0.6 m.
Scenario lookAtTable() {
  Scenario s = lookAtPlane();
  s.name = "look-at-table";
  s.description = "The look-at draws' table: a 2 x 1.5 m top with a box and a ball, 0.6 m away, over a floor";
  s.scene.raycast_scene = std::make_shared<const RaycastScene>(table());
  s.scene.scene_name = "table with a box and a ball over a floor";
  return s;
}

// Paper experiment 4: the paper-6dof run with an occluder covering 15% of
// the image (a textured patch, 124 x 93 px) that slides in from the right
// edge from iteration 10 on, 6 px per iteration, and stays once whole
// (iteration 31), long before the goal. The method is robust (robust
// weights in both stages): without them the histogram law chases the
// occluder and runs away, and the photometric finish stops 1.4 mm short
// (docs/robustness.md).
Scenario paperOcclusion() {
  Scenario s = paper6dof();
  s.name = "paper-occlusion";
  s.description = "Paper experiment 4: paper-6dof with a 15% occluder sliding in from iteration 10, robust weights";
  s.perturb.occluder = paperOccluder();
  s.method = method("robust");
  return s;
}

}  // namespace

void Scene::validate() const {
  camera.validate();
  if (width < 1 || height < 1) detail::fail("Image size must be positive, got ", width, " x ", height, ".");
  if (!(std::isfinite(distance_m) && distance_m > 0))
    detail::fail("The desired distance must be finite and positive, got ", distance_m, " m.");
  if (!(std::isfinite(constant_z) && constant_z > 0))
    detail::fail("Constant depth Z must be finite and positive, got ", constant_z, " m.");
  if (!raycast_scene && !(std::isfinite(plane_width_m) && plane_width_m > 0 && std::isfinite(plane_height_m) &&
                          plane_height_m > 0))
    detail::fail("The plane's size must be finite and positive, got ", plane_width_m, " x ", plane_height_m, " m.");
  render.validate();
  raycast.validate();
}

std::vector<std::string> scenarioNames() {
  return {"look-at-plane", "look-at-table", "paper-4dof", "paper-6dof", "paper-nonplanar", "paper-occlusion",
          "visp-photometric", "wide-6dof"};
}

Scenario scenario(const std::string& name) {
  if (name == "look-at-plane") return lookAtPlane();
  if (name == "look-at-table") return lookAtTable();
  if (name == "paper-4dof") return paper4dof();
  if (name == "paper-6dof") return paper6dof();
  if (name == "paper-nonplanar") return paperNonplanar();
  if (name == "paper-occlusion") return paperOcclusion();
  if (name == "visp-photometric") return vispPhotometric();
  if (name == "wide-6dof") return wide6dof();
  std::string known;
  for (const auto& n : scenarioNames()) known += (known.empty() ? "" : ", ") + n;
  detail::fail("Unknown scenario '", name, "'; known scenarios: ", known, ".");
}

}  // namespace histvs::sim
