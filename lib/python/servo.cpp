// The servo (servo.hpp): set the goal, then one step per frame, each
// returning the velocity to send with a status and a sentence. Statuses are
// the library's spellings ("running", "stage-switched", "converged", ...).
// A step runs with the GIL released; the frame's arrays are read in place
// during the call only, and the desired frame is copied by the library.
#include <cstdio>
#include <optional>

#include "bindings.hpp"
#include "histvs/report.hpp"
#include "histvs/texture_coverage.hpp"

namespace histvs::python {

namespace {

void bindStopRules(py::module_& m) {
  py::class_<TextureCoverageOptions> t(m, "TextureCoverageOptions",
                                       "What counts as untextured: tiles whose grey levels span at most max_range.");
  t.def(py::init<>(), "16-pixel tiles, a range of at most 1 grey level.")
      .def_readwrite("tile", &TextureCoverageOptions::tile, "Tile side, pixels.")
      .def_readwrite("max_range", &TextureCoverageOptions::max_range, "A tile spanning at most this many levels is untextured.")
      .def("validate", &TextureCoverageOptions::validate, "Raises ValueError naming the bad field.");
  copyable(t);

  m.def(
      "untextured_fraction",
      [](py::handle image, const TextureCoverageOptions& o) {
        const GreyView im = greyView(image, "image");
        py::gil_scoped_release nogil;
        return untexturedFraction(im, o);
      },
      py::arg("image"), py::arg("options") = TextureCoverageOptions{},
      "The fraction in [0, 1] of an image's whole tiles without texture (the scene-lost rule's measure, "
      "docs/derivation.md [scene-lost]).");

  py::class_<OscillationRule> o(m, "OscillationRule",
                                "When the velocity oscillates, and how many times the servo halves its gain then "
                                "(docs/derivation.md [oscillation-rule]).");
  o.def(py::init<>(), "A window of 36 steps, correlation -0.6, amplitude 1e-4, at most 3 halvings.")
      .def_readwrite("window", &OscillationRule::window, "Steps the rule looks at (0: never).")
      .def_readwrite("correlation", &OscillationRule::correlation,
                     "The velocity oscillates when its autocorrelation at some lag falls below this ...")
      .def_readwrite("amplitude", &OscillationRule::amplitude,
                     "... and its motion per period exceeds this (a fraction of Z, or radians).")
      .def_readwrite("max_reductions", &OscillationRule::max_reductions,
                     "Times the gain may be halved; after that, a stall is reported as 'oscillating'.")
      .def("validate", &OscillationRule::validate, "Raises ValueError naming the bad field.");
  copyable(o);

  py::class_<RollSearchRule> rs(m, "RollSearchRule",
                                "What a stall of the last stage tries before it is reported: the roll about the "
                                "optical axis that makes the view match better (docs/derivation.md [roll-search]).");
  rs.def(py::init<>(), "3 tries, turns by multiples of 15 deg, a turn kept when its error is below 0.95 times the "
                       "unturned view's, and only when a step's turn raises the error less than twice; a half turn when none is.")
      .def_readwrite("tries", &RollSearchRule::tries, "Searches per run (0: never).")
      .def_readwrite("step_deg", &RollSearchRule::step_deg, "The turns tried: the multiples of this, degrees.")
      .def_readwrite("ratio", &RollSearchRule::ratio,
                     "A turn is made when its first-stage error is below this times the unturned view's.")
      .def_readwrite("sharpness", &RollSearchRule::sharpness,
                     "The servo turns only when a step's turn either way raises the error by less than this factor "
                     "(the view is not aligned; 0: no such test, and no half turn).")
      .def_readwrite("half_turn_progress", &RollSearchRule::half_turn_progress,
                     "When no turn matches better, the view is not aligned and no stage after the first brought its "
                     "error below this fraction of its first, turn by 180 deg (0: never).")
      .def("validate", &RollSearchRule::validate, "Raises ValueError naming the bad field.");
  copyable(rs);

  py::class_<StopRules> s(m, "StopRules",
                          "When the servo stops: converged, stalled, scene lost, iteration limit "
                          "(docs/derivation.md [stop-rules], [scene-lost]).");
  s.def(py::init<>(), "The library's defaults.")
      .def_readwrite("max_iterations", &StopRules::max_iterations, "Steps before 'iteration-limit'.")
      .def_readwrite("feature_error", &StopRules::feature_error, "Converged when the feature error falls to this (0: never).")
      .def_readwrite("velocity", &StopRules::velocity, "Converged when |v| stays below this (0: never).")
      .def_readwrite("velocity_patience", &StopRules::velocity_patience, "... for this many consecutive iterations.")
      .def_readwrite("stall_iterations", &StopRules::stall_iterations,
                     "Stalled when the best error of the last this-many iterations improves by less than stall_ratio "
                     "(0: never).")
      .def_readwrite("stall_ratio", &StopRules::stall_ratio, "The stall rule's fraction.")
      .def_readwrite("lost_untextured", &StopRules::lost_untextured,
                     "Scene lost when the untextured fraction exceeds the desired view's by more than this (0: never).")
      .def_readwrite("texture", &StopRules::texture, "The TextureCoverageOptions of that rule.")
      .def_readwrite("lost_rising_iterations", &StopRules::lost_rising_iterations,
                     "Scene lost when the error rose at each of this many iterations (0: never) ...")
      .def_readwrite("lost_rising_ratio", &StopRules::lost_rising_ratio, "... and stands above this times its best.")
      .def_readwrite("oscillation", &StopRules::oscillation, "The OscillationRule.")
      .def_readwrite("roll_search", &StopRules::roll_search, "The RollSearchRule: what a stall of the last stage tries first.")
      .def_readwrite("workspace_radius", &StopRules::workspace_radius,
                     "Metres (0: none): the servo holds the camera within this of where it started, on its own "
                     "account of the velocities sent, sliding it along the sphere; held there without progress it "
                     "ends as 'workspace-limit' (docs/derivation.md [workspace-hold]).")
      .def("validate", &StopRules::validate, "Raises ValueError naming the first bad field.")
      .def("to_json", [](const StopRules& r) { return toPython(toJson(r)); }, "Every rule, as a dict.");
  copyable(s);
}

void bindStep(py::module_& m) {
  py::class_<ServoStep>(m, "Step", "What one servo step returns.")
      .def_property_readonly(
          "velocity", [](const ServoStep& s) { return Vector6d(s.velocity); },
          "The camera velocity (vx, vy, vz, wx, wy, wz) to send, m/s and rad/s, camera frame (a new float64 "
          "array of 6); zero once the servo has stopped.")
      .def_property_readonly(
          "requested", [](const ServoStep& s) { return Vector6d(s.requested); },
          "What the velocity law asked for, before the robot's limits (a new float64 array of 6).")
      .def_readonly("status", &ServoStep::status,
                    "'running', 'stage-switched', 'gain-lowered', or a final one: 'converged', 'stalled', "
                    "'oscillating', 'scene-lost', 'iteration-limit', 'workspace-limit', 'failed'; 'rolling' while the camera "
                    "turns by what the roll search found (RollSearchRule).")
      .def_readonly("message", &ServoStep::message, "A sentence on what happened; empty while running.")
      .def_readonly("feature_error", &ServoStep::feature_error, "The stage's feature error at this frame.")
      .def_readonly("stage", &ServoStep::stage, "The stage that evaluated this frame (0-based).")
      .def_readonly("iteration", &ServoStep::iteration, "Steps before this one since set_desired.")
      .def_readonly("mu", &ServoStep::mu, "The LM damping this step used.")
      .def_readonly("gain_scale", &ServoStep::gain_scale,
                    "The factor on the law's gain this step used (halved when the velocity oscillates).")
      .def_property_readonly("finished", &ServoStep::finished, "Whether the status is final.")
      .def("__repr__", [](const ServoStep& s) {
        char buf[200];
        std::snprintf(buf, sizeof buf, "Step(iteration=%d, stage=%d, status='%s', feature_error=%.6g, |v|=%.3g)",
                      s.iteration, s.stage, toString(s.status).c_str(), s.feature_error, s.velocity.norm());
        return std::string(buf);
      });
}

void bindServoClass(py::module_& m) {
  py::class_<PyServo>(m, "Servo",
                      "A whole visual-servoing method behind two calls: set_desired(image), then step(image) per "
                      "frame, returning the velocity to send with a status (servo.hpp).")
      .def(py::init([](py::handle method, const CameraParameters& camera, int width, int height, const StopRules& stop,
                       const RobotModel& robot) {
             return std::make_unique<PyServo>(methodOf(method), camera, width, height, stop, robot);
           }),
           py::arg("method") = kDefaultMethod, py::arg("camera") = CameraParameters{}, py::arg("width") = 320,
           py::arg("height") = 240, py::arg("stop") = StopRules{}, py::arg("robot") = RobotModel{},
           "The stages, law and switch rule of a method (a name or a Method), for images of width x height seen "
           "by the camera; `robot` is what it knows of the robot (RobotModel: told a delay, it compensates it; "
           "told limits, it keeps its output within them). Raises ValueError on a bad method, camera, size, rule "
           "or robot.")
      .def(
          "set_desired",
          [](PyServo& s, py::handle image, py::handle depth, double z, py::handle colour) {
            const Frame f = frameOf(image, depth, z, s.width, s.height, colour);
            {
              py::gil_scoped_release nogil;
              s.servo.setDesired(f);
            }
            s.desired_z = z;
          },
          py::arg("image"), py::arg("depth") = py::none(), py::arg("z") = 1.0, py::arg("colour") = py::none(),
          "Sets the goal and (re)starts the servo: a uint8 image (height, width), optionally its float32 depth "
          "map (metres; 0 not measured, +inf nothing there), and the constant depth z, which step then takes "
          "unless given another. The library copies what it keeps: the arrays may change afterwards.")
      .def(
          "step",
          [](PyServo& s, py::handle image, py::handle depth, std::optional<double> z, py::handle colour) {
            const Frame f = frameOf(image, depth, z.value_or(s.desired_z), s.width, s.height, colour);
            py::gil_scoped_release nogil;
            return s.servo.step(f);
          },
          py::arg("image"), py::arg("depth") = py::none(), py::arg("z") = py::none(), py::arg("colour") = py::none(),
          "One iteration on the current frame (read in place during the call, never copied): the Step with the "
          "velocity to send. z: the constant depth, by default set_desired's. Raises ValueError before "
          "set_desired, after a final status, or on a bad frame.")
      .def_property_readonly(
          "has_desired", [](const PyServo& s) { return s.servo.hasDesired(); }, "Whether set_desired has run.")
      .def_property_readonly(
          "finished", [](const PyServo& s) { return s.servo.finished(); }, "Whether the last step's status was final.")
      .def_property_readonly(
          "status", [](const PyServo& s) { return s.servo.status(); }, "The last step's status ('running' before any).")
      .def_property_readonly(
          "message", [](const PyServo& s) { return s.servo.message(); }, "The last step's sentence.")
      .def_property_readonly(
          "iteration", [](const PyServo& s) { return s.servo.iteration(); }, "Steps taken since set_desired.")
      .def_property_readonly(
          "stage", [](const PyServo& s) { return s.servo.stage(); }, "The stage the next frame goes to (0-based).")
      .def_property_readonly(
          "stage_count", [](const PyServo& s) { return s.servo.stageCount(); }, "Number of stages.")
      .def(
          "stage_name", [](const PyServo& s, int stage) { return s.servo.stageName(stage); }, py::arg("stage"),
          "The name of a stage; raises ValueError for a stage that does not exist.")
      .def_property_readonly(
          "switch_iterations", [](const PyServo& s) { return s.servo.switchIterations(); },
          "Iteration at which stage k + 1 began (-1 until it has), k = 0 .. stage_count - 2.")
      .def_property_readonly(
          "name", [](const PyServo& s) { return s.servo.name(); }, "The method's name.")
      .def_property_readonly(
          "method", [](const PyServo& s) { return *s.servo.method(); }, "The Method the servo was built from (a copy).")
      .def_property_readonly(
          "control", [](const PyServo& s) { return s.servo.control(); },
          "The current stage's ControlOptions (its own or the method's; a copy).")
      .def_property_readonly(
          "switch_rule", [](const PyServo& s) { return s.servo.switchRule(); }, "The SwitchRule (a copy).")
      .def_property_readonly(
          "stop_rules", [](const PyServo& s) { return s.servo.stopRules(); }, "The StopRules (a copy).")
      .def_property_readonly(
          "robot", [](const PyServo& s) { return s.servo.robot(); }, "The RobotModel (a copy).")
      .def_readonly("camera", &PyServo::camera, "The Camera.")
      .def_readonly("width", &PyServo::width, "Image width, pixels.")
      .def_readonly("height", &PyServo::height, "Image height, pixels.")
      .def(
          "to_json", [](const PyServo& s) { return toPython(toJson(s.servo)); },
          "The set-up and state: method, law, rules, stage, status and switch iterations, as a dict.");
}

}  // namespace

void bindServo(py::module_& m) {
  bindStopRules(m);
  bindStep(m);
  bindServoClass(m);
  m.def("is_final", &isFinal, py::arg("status"), "Whether a status ends the servo.");
}

}  // namespace histvs::python
