// The loop of examples/python/closed_loop.py (servo_loop), run natively so
// that bench/python_loop.py can time the two: make the renderer and the
// servo, set the desired view, then render the current view, step the
// servo, take the true pose error and integrate the camera (wMc <- wMc
// exp(v dt), docs/derivation.md [integration]) until the servo stops. Same
// renderer, servo and arithmetic as the Python loop, so both follow the
// same trajectory bit for bit.
#include <chrono>

#include "sim_bindings.hpp"
#include "histvs/opencv_interop.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"

namespace histvs::python {

namespace {

struct NativeLoop {
  double seconds = 0;  // the whole loop, set-up included
  int iterations = 0;
  ServoStatus status = ServoStatus::running;
  PoseError final_error;
};

NativeLoop runNative(const sim::Scenario& s, int max_iterations) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  const sim::Scene& sc = s.scene;
  std::string label;
  const std::unique_ptr<sim::SceneRenderer> renderer = sim::makeRenderer(sc, label);
  Servo servo(s.method, sc.camera, sc.width, sc.height, s.stop);
  Vector6d d;
  d << 0, 0, sc.distance_m, 0, 0, 0;
  const Pose cdMo = poseFromVector(d);
  sim::Rendering rd;
  renderer->render(cdMo, sc.camera, sc.width, sc.height, rd);
  servo.setDesired({histvs::greyView(rd.image), histvs::depthView(rd.depth), sc.constant_z});
  Pose wMc = (poseFromVector(s.init).inverse() * cdMo).inverse();
  NativeLoop out;
  for (int i = 0; i < max_iterations; ++i) {
    renderer->render(wMc.inverse(), sc.camera, sc.width, sc.height, rd);
    rd.depth.setTo(sc.constant_z, rd.depth <= 0);
    const ServoStep st = servo.step({histvs::greyView(rd.image), histvs::depthView(rd.depth), sc.constant_z});
    out.final_error = poseError(cdMo * wMc);
    ++out.iterations;
    out.status = st.status;
    if (st.finished()) break;
    wMc = wMc * expSE3(st.velocity * s.loop.dt);
  }
  out.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return out;
}

}  // namespace

void bindTiming(py::module_& m) {
  m.def(
      "native_loop",
      [](const sim::Scenario& s, int max_iterations) {
        NativeLoop r;
        {
          py::gil_scoped_release nogil;
          r = runNative(s, max_iterations);
        }
        py::dict d;
        d["seconds"] = r.seconds;
        d["iterations"] = r.iterations;
        d["status"] = toString(r.status);
        d["final_error"] = r.final_error;
        return d;
      },
      py::arg("scenario"), py::arg("max_iterations") = 1500,
      "Runs examples/python/closed_loop.py's loop natively (renderer, servo, pose error and integration in C++) "
      "on a scenario until the servo stops or max_iterations: {'seconds': the whole loop with its set-up, "
      "'iterations', 'status': the last status, 'final_error': PoseError of c*Mc}. For bench/python_loop.py.");
}

}  // namespace histvs::python
