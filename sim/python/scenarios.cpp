// Named closed-loop set-ups (scenario.hpp) and what runs them: the scene,
// the method, the rules and the perturbations of each preset; one run of
// it (runScenario) with the GIL released; the conditions of the studies;
// and the simulated plant, a free-flying camera in front of a scene
// (docs/derivation.md [integration]) that a Python loop or run_servo drives.
#include "sim_bindings.hpp"
#include "histvs/report.hpp"
#include "histvs_sim/plant/conditions.hpp"
#include "histvs_sim/plant/perturbation.hpp"
#include "histvs_sim/plant/simulated_plant.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

namespace histvs::python {

namespace {

void bindPerturbations(py::module_& m) {
  py::class_<sim::Occluder> o(m, "Occluder",
                              "A rectangle of the image's aspect ratio covering area_fraction of it, from "
                              "start_iteration on, moving velocity px per iteration for travel_iterations.");
  o.def(py::init<>(), "None (area_fraction 0).")
      .def_readwrite("area_fraction", &sim::Occluder::area_fraction, "0: none; up to 1.")
      .def_readwrite("start_iteration", &sim::Occluder::start_iteration, "The iteration it appears at.")
      .def_readwrite("centre_x", &sim::Occluder::centre_x, "Centre, fraction of the width.")
      .def_readwrite("centre_y", &sim::Occluder::centre_y, "Centre, fraction of the height.")
      .def_readwrite("velocity_x_px", &sim::Occluder::velocity_x_px, "Pixels per iteration along u.")
      .def_readwrite("velocity_y_px", &sim::Occluder::velocity_y_px, "Pixels per iteration along v.")
      .def_readwrite("travel_iterations", &sim::Occluder::travel_iterations, "Iterations it moves, then stays.")
      .def_readwrite("grey", &sim::Occluder::grey, "Its face's grey level, or -1 for a procedural texture.")
      .def_readwrite("seed", &sim::Occluder::seed, "Seed of the procedural face.")
      .def("validate", &sim::Occluder::validate, "Raises ValueError naming the bad field.");
  copyable(o);
  m.def("paper_occluder", &sim::paperOccluder,
        "The paper's experiment 4: 15% of the image, sliding in from the right from iteration 10, 6 px per "
        "iteration.");

  py::class_<sim::Lighting> l(m, "Lighting", "I' = gain I + offset + ramp (u / (W - 1) - 1/2) from start_iteration on.");
  l.def(py::init<>(), "No change.")
      .def_readwrite("gain", &sim::Lighting::gain, "Exposure gain.")
      .def_readwrite("offset", &sim::Lighting::offset, "Grey-level offset.")
      .def_readwrite("ramp", &sim::Lighting::ramp, "Grey levels across the image, left to right.")
      .def_readwrite("start_iteration", &sim::Lighting::start_iteration, "The iteration it starts at.")
      .def("active", &sim::Lighting::active, "Whether it changes anything.")
      .def("validate", &sim::Lighting::validate, "Raises ValueError naming the bad field.");
  copyable(l);

  py::class_<sim::SensorNoise> n(m, "SensorNoise", "Gaussian noise of sigma grey levels, repeatable for the seed.");
  n.def(py::init<>(), "None.")
      .def_readwrite("sigma", &sim::SensorNoise::sigma, "Grey levels; 0: none.")
      .def_readwrite("seed", &sim::SensorNoise::seed, "Seed, with the iteration, of each frame's noise.")
      .def("validate", &sim::SensorNoise::validate, "Raises ValueError naming the bad field.");
  copyable(n);

  py::class_<sim::Material> mat(m, "Material", "Blinn-Phong: ks in [0, 1] weighs the specular lobe, shininess > 0.");
  mat.def(py::init<>(), "Lambertian (ks 0).")
      .def(py::init([](double ks, double shininess) { return sim::Material{ks, shininess}; }), py::arg("ks"),
           py::arg("shininess"), "A glossy material.")
      .def_readwrite("ks", &sim::Material::ks, "Specular coefficient, 0..1.")
      .def_readwrite("shininess", &sim::Material::shininess, "Blinn-Phong exponent, > 0.")
      .def("validate", &sim::Material::validate, "Raises ValueError naming the bad field.");
  copyable(mat);

  py::class_<sim::PointLight> pl(m, "PointLight",
                                 "A point light fixed to the camera (a ring light) or the world: Lambertian and "
                                 "Blinn-Phong shading, E = intensity (reference_distance_m / r)^2 (docs/lighting.md).");
  pl.def(py::init<>(), "A ring light at the camera centre, intensity 1, ambient 0.3.")
      .def_property(
          "attached", [](const sim::PointLight& l) { return std::string(sim::toString(l.attached)); },
          [](sim::PointLight& l, const std::string& v) { l.attached = sim::parseLightAttachment(v); },
          "'camera' or 'world'.")
      .def_readwrite("position", &sim::PointLight::position, "Metres, in the camera or the world frame.")
      .def_readwrite("intensity", &sim::PointLight::intensity, "E at the reference distance, relative to the albedo.")
      .def_readwrite("ambient", &sim::PointLight::ambient, "0..1: the part no direct light reaches.")
      .def_readwrite("reference_distance_m", &sim::PointLight::reference_distance_m,
                     "Metres; 0: the desired camera's distance when given to a plant, 1 m elsewhere.")
      .def("validate", &sim::PointLight::validate, "Raises ValueError naming the bad field.");
  copyable(pl);

  py::class_<sim::ShadowDisc> sd(m, "ShadowDisc",
                                 "A disc (world frame) that blocks the point light from start_iteration on; its "
                                 "shadow is drawn, the disc is not.");
  sd.def(py::init<>(), "None (radius 0).")
      .def_readwrite("centre", &sim::ShadowDisc::centre, "Metres, world frame.")
      .def_readwrite("normal", &sim::ShadowDisc::normal, "Its normal, world frame.")
      .def_readwrite("radius_m", &sim::ShadowDisc::radius_m, "Metres, > 0.")
      .def_readwrite("start_iteration", &sim::ShadowDisc::start_iteration, "The iteration its shadow falls at.")
      .def("validate", &sim::ShadowDisc::validate, "Raises ValueError naming the bad field.");
  copyable(sd);

  py::class_<sim::Illumination> il(m, "Illumination",
                                   "What the renderer is lit by beyond the scene's own light: a point light, a "
                                   "material for every surface, a shadow disc (each None when absent).");
  il.def(py::init<>(), "None.")
      .def_readwrite("light", &sim::Illumination::light, "A PointLight or None.")
      .def_readwrite("material", &sim::Illumination::material, "A Material or None.")
      .def_readwrite("shadow", &sim::Illumination::shadow, "A ShadowDisc or None.")
      .def("any", &sim::Illumination::any, "Whether any is set.")
      .def("validate", &sim::Illumination::validate, "Raises ValueError naming the bad value.");
  copyable(il);

  py::class_<sim::MotionBlur> mb(m, "MotionBlur",
                                 "Each frame averages subframes renders along the camera's last motion over an "
                                 "exposure of exposure_s seconds (0: sharp).");
  mb.def(py::init<>(), "None (exposure 0).")
      .def_readwrite("exposure_s", &sim::MotionBlur::exposure_s, "Seconds, >= 0.")
      .def_readwrite("subframes", &sim::MotionBlur::subframes, "Renders averaged, 1..64.")
      .def("active", &sim::MotionBlur::active, "Whether it blurs.")
      .def("validate", &sim::MotionBlur::validate, "Raises ValueError naming the bad field.");
  copyable(mb);

  py::class_<sim::Perturbations> p(m, "Perturbations", "What the world does to the current images.");
  p.def(py::init<>(), "None.")
      .def_readwrite("occluder", &sim::Perturbations::occluder, "The Occluder.")
      .def_readwrite("lighting", &sim::Perturbations::lighting, "The Lighting change.")
      .def_readwrite("noise", &sim::Perturbations::noise, "The SensorNoise.")
      .def_readwrite("illumination", &sim::Perturbations::illumination,
                     "The Illumination of every render, the desired one included.")
      .def_readwrite("blur", &sim::Perturbations::blur, "The MotionBlur.")
      .def("any", &sim::Perturbations::any, "Whether the occluder, the lighting change or the noise is active.")
      .def("validate", &sim::Perturbations::validate, "Raises ValueError naming the bad value.");
  copyable(p);

  m.def("condition_names", &sim::conditionNames, "The study conditions: nominal, occlusion, exposure, lighting, noise, ring-light, specular, shadow, blur.");
  m.def("condition_pairs", &sim::conditionPairs,
        "Every condition, then every pair that combines ('occlusion+lighting', ...).");
  m.def("describe_conditions", &sim::describeConditions, "One line per condition.");
  m.def("apply_condition", &sim::applyCondition, py::arg("scenario"), py::arg("name"),
        "Sets the scenario's perturbations for a condition or a combination such as 'occlusion+lighting', in place; "
        "raises ValueError on an unknown name or parts that set the same perturbation.");
}

void bindScene(py::module_& m) {
  py::class_<sim::RenderOptions> ro(m, "RenderOptions", "The planar renderer's supersampling and background.");
  ro.def(py::init<>(), "1 sample per pixel, background 0.")
      .def_readwrite("supersampling", &sim::RenderOptions::supersampling, "k: k x k samples per pixel.")
      .def_readwrite("background", &sim::RenderOptions::background, "Grey level of pixels that see nothing.");
  copyable(ro);
  py::class_<sim::RaycastOptions> rc(m, "RaycastOptions", "The ray caster's supersampling, background and threads.");
  rc.def(py::init<>(), "1 sample per pixel, background 0, all cores.")
      .def_readwrite("supersampling", &sim::RaycastOptions::supersampling, "k: k x k samples per pixel, 1..16.")
      .def_readwrite("background", &sim::RaycastOptions::background, "Grey level of samples that see nothing.")
      .def_readwrite("threads", &sim::RaycastOptions::threads, "Threads rendering tiles; 0: all cores.")
      .def_readwrite("colour", &sim::RaycastOptions::colour, "Render the textures' colour planes as well.");
  copyable(rc);

  py::class_<sim::Scene> s(m, "Scene", "What the camera looks at, and with which camera (scenario.hpp).");
  s.def(py::init([] { return sim::scenario("paper-6dof").scene; }),
        "The scene histvs servo runs with no options (paper-6dof): the paper's camera at 320 x 240 before the "
        "default texture on a 1.44 x 1.032 m plane 0.8 m away, constant depth 0.8 m.")
      .def_readwrite("camera", &sim::Scene::camera, "The Camera.")
      .def_readwrite("width", &sim::Scene::width, "Image width, pixels.")
      .def_readwrite("height", &sim::Scene::height, "Image height, pixels.")
      .def_readwrite("plane_width_m", &sim::Scene::plane_width_m, "The plane's width, m.")
      .def_readwrite("plane_height_m", &sim::Scene::plane_height_m, "The plane's height, m.")
      .def_readwrite("texture_path", &sim::Scene::texture_path, "Texture file; '' for the default texture.")
      .def_readwrite("colour", &sim::Scene::colour,
                     "A colour camera: R, G, B rendered (the default texture the colour Klimt), frames carry the "
                     "planes, the grey image is their luma.")
      .def_property(
          "distance_m", [](const sim::Scene& sc) { return sc.distance_m; },
          [](sim::Scene& sc, double v) {
            // As histvs servo --distance: the constant depth follows the
            // distance unless it was set apart.
            if (sc.constant_z == sc.distance_m) sc.constant_z = v;
            sc.distance_m = v;
          },
          "Desired camera to scene distance, m. Setting it moves constant_z with it, unless constant_z was set "
          "to another value (as histvs servo --distance and --z).")
      .def_property(
          "raycast_scene",
          [](const sim::Scene& sc) {
            return sc.raycast_scene ? py::cast(std::const_pointer_cast<sim::RaycastScene>(sc.raycast_scene))
                                    : py::object(py::none());
          },
          [](sim::Scene& sc, std::shared_ptr<sim::RaycastScene> r) { sc.raycast_scene = std::move(r); },
          "A RaycastScene in place of the plane, or None.")
      .def_readwrite("scene_name", &sim::Scene::scene_name, "The ray-cast scene's name in reports.")
      .def_readwrite("raycast", &sim::Scene::raycast, "The RaycastOptions.")
      .def_readwrite("render", &sim::Scene::render, "The planar RenderOptions.")
      .def_readwrite("constant_z", &sim::Scene::constant_z,
                     "The constant depth frames report, m; it follows distance_m until set to another value.")
      .def_property_readonly(
          "desired_pose",
          [](const sim::Scene& sc) {
            Vector6d d;
            d << 0, 0, sc.distance_m, 0, 0, 0;
            return poseFromVector(d);
          },
          "cdMo: the desired camera's pose of the scene, fronto-parallel at distance_m.")
      .def("validate", &sim::Scene::validate, "Raises ValueError naming the first bad field.");
  copyable(s);

  py::class_<sim::Scenario> sc(m, "Scenario", "A named closed-loop set-up: scene, offset, method, rules, perturbations.");
  sc.def(py::init<>(), "An empty scenario (histvs.scenario(name) gives the presets).")
      .def_readwrite("name", &sim::Scenario::name, "Its name.")
      .def_readwrite("description", &sim::Scenario::description, "One line on it.")
      .def_readwrite("scene", &sim::Scenario::scene, "The Scene.")
      .def_readwrite("init", &sim::Scenario::init,
                     "The initial camera in the desired camera frame, c*Mc, as (tx, ty, tz, theta-u): m and rad.")
      .def_readwrite("method", &sim::Scenario::method, "The Method.")
      .def_readwrite("stop", &sim::Scenario::stop, "The StopRules.")
      .def_readwrite("loop", &sim::Scenario::loop, "The LoopOptions.")
      .def_readwrite("perturb", &sim::Scenario::perturb, "The Perturbations of the current images.")
      .def_readwrite("robot", &sim::Scenario::robot,
                     "The RobotSetup: the robot that carries the camera, what the servo is told of it, its "
                     "calibration errors.")
      .def("__repr__", [](const sim::Scenario& x) { return "Scenario('" + x.name + "': " + x.description + ")"; });
  copyable(sc);

  m.def("scenario_names", &sim::scenarioNames, "The presets' names.");
  m.def("scenario", &sim::scenario, py::arg("name"), "A new Scenario of a preset; raises ValueError listing the known names.");

  py::class_<sim::ScenarioRun>(m, "ScenarioRun", "One run of a scenario: its summary and images.")
      .def_readonly("summary", &sim::ScenarioRun::summary, "The ServoSummary.")
      .def_property_readonly(
          "desired", [](const sim::ScenarioRun& r) { return matToArray(r.desired); }, "The desired image, uint8.")
      .def_property_readonly(
          "initial", [](const sim::ScenarioRun& r) { return matToArray(r.initial); }, "The initial image, uint8.")
      .def_property_readonly(
          "final_image", [](const sim::ScenarioRun& r) { return matToArray(r.final_image); },
          "The last frame the servo saw, uint8.")
      .def_property_readonly(
          "servo", [](const sim::ScenarioRun& r) { return toPython(r.servo); }, "The servo's set-up and state, a dict.")
      .def_readonly("texture", &sim::ScenarioRun::texture, "The texture used: a path, 'procedural' or the scene's name.")
      .def_readonly("travel_m", &sim::ScenarioRun::travel_m, "The camera centre's path length, m.")
      .def_readonly("reach_m", &sim::ScenarioRun::reach_m, "The camera centre's farthest from the start, m.");

  m.def(
      "run_scenario",
      [](const sim::Scenario& s, py::handle progress) {
        const ProgressCallback cb = progressOf(progress);
        py::gil_scoped_release nogil;
        return sim::runScenario(s, cb);
      },
      py::arg("scenario"), py::arg("progress") = py::none(),
      "Builds the scene and the servo, takes the desired frame, servos until the servo stops (the GIL released, "
      "progress(record) called after each iteration if given). Raises ValueError on a bad scenario or a desired "
      "view the scene does not cover.");
}

// A read-only view of one of the plant's buffers, keeping the plant alive.
template <class T>
py::array bufferView(const cv::Mat& m, py::handle plant) {
  py::array a(py::dtype::of<T>(), {m.rows, m.cols}, {static_cast<py::ssize_t>(m.step[0]), static_cast<py::ssize_t>(sizeof(T))},
              m.data, plant);
  a.attr("setflags")(py::arg("write") = false);
  return a;
}

void bindPlant(py::module_& m) {
  py::class_<sim::SimulatedPlant, Plant>(m, "SimulatedPlant",
                                  "A free-flying camera in front of a scene: it integrates the velocity, wMc <- wMc "
                                  "exp(v dt), renders the image and exact depth, and knows the true pose error.")
      .def(py::init([](const PyRenderer& r, const Pose& cdMo, const Pose& cdMc, double constant_z) {
             return std::make_unique<sim::SimulatedPlant>(r.make(), r.camera, r.width, r.height, cdMo, cdMc, constant_z);
           }),
           py::arg("renderer"), py::arg("desired_pose"), py::arg("initial_offset"), py::arg("constant_z"),
           "A plant drawing through a Renderer (the same scene, camera and size), the desired camera at "
           "desired_pose (cdMo, 4 x 4), the camera starting at initial_offset in the desired camera frame (cdMc, "
           "4 x 4), frames reporting constant_z.")
      .def_static(
          "from_scenario",
          [](const sim::Scenario& s) {
            const std::shared_ptr<PyRenderer> r = rendererOf(s.scene);
            Vector6d d;
            d << 0, 0, s.scene.distance_m, 0, 0, 0;
            auto p = std::make_unique<sim::SimulatedPlant>(r->make(), r->camera, r->width, r->height, poseFromVector(d),
                                                           poseFromVector(s.init), s.scene.constant_z);
            p->setPerturbations(s.perturb);
            p->setRobot(s.robot.robot);
            return p;
          },
          py::arg("scenario"), "The plant runScenario builds for a scenario, with its perturbations and its robot.")
      .def(
          "observe",
          [](py::object self) {
            auto& p = self.cast<sim::SimulatedPlant&>();
            Frame f;
            {
              py::gil_scoped_release nogil;
              f = p.observe();
            }
            return py::make_tuple(bufferView<std::uint8_t>(p.last().image, self),
                                  bufferView<float>(p.last().depth, self), f.constant_z);
          },
          "(image, depth, z): the frame at the current pose, perturbed as set. The arrays are read-only views of "
          "the plant's buffers, valid until the next observe() or render_at(); copy them to keep them.")
      .def(
          "actuate",
          [](sim::SimulatedPlant& p, const Vector6d& v, double dt) {
            py::gil_scoped_release nogil;
            p.actuate(v, dt);
          },
          py::arg("velocity"), py::arg("dt"), "Applies the camera-frame velocity (6) for dt seconds.")
      .def(
          "pose_error", [](const sim::SimulatedPlant& p) { return *p.poseError(); },
          "The true pose error of c*Mc (PoseError).")
      .def_property_readonly("cMo", &sim::SimulatedPlant::cMo, "The scene in the camera frame, 4 x 4.")
      .def_property_readonly("cdMc", &sim::SimulatedPlant::cdMc, "The camera in the desired camera frame, 4 x 4.")
      .def(
          "render_at",
          [](sim::SimulatedPlant& p, const Pose& cMo) {
            {
              py::gil_scoped_release nogil;
              p.renderAt(cMo);
            }
            return py::make_tuple(matToArray(p.last().image), matToArray(p.last().depth));
          },
          py::arg("pose"), "(image, depth) at an arbitrary pose cMo, new arrays.")
      .def("set_perturbations", &sim::SimulatedPlant::setPerturbations, py::arg("perturbations"),
           "Occluder, lighting and noise for the frames observe() returns from now on.")
      .def("set_robot", &sim::SimulatedPlant::setRobot, py::arg("robot"),
           "The RobotOptions of the robot that applies the velocities from now on (delay, limits, noise, jitter).")
      .def_property_readonly("travel", &sim::SimulatedPlant::travel, "The camera centre's path length so far, m.")
      .def("describe", [](const sim::SimulatedPlant& p) { return p.renderer().describe(); }, "The renderer and scene.");
}

}  // namespace

void bindScenarios(py::module_& m) {
  bindPerturbations(m);
  bindScene(m);
  bindPlant(m);
}

}  // namespace histvs::python
