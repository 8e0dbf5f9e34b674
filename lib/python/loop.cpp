// The closed loop around a servo (servo_loop.hpp): run_servo drives a plant
// until the servo stops, with a record per iteration and a summary. The
// plant is a C++ Plant (the simulator's SimulatedPlant), run with the GIL
// released throughout, or any Python object with observe(), actuate(velocity,
// dt) and optionally pose_error(): the loop then takes the GIL for each of
// those calls only.
#include <cstdio>

#include "bindings.hpp"
#include "histvs/report.hpp"
#include "histvs/servo_loop.hpp"

namespace histvs::python {

namespace {

// A plant written in Python. observe() returns (image, depth or None, z);
// the arrays are kept until the next observe(), which is longer than the
// loop reads them (until the next actuate).
class PythonPlant : public Plant {
 public:
  PythonPlant(py::object plant, int width, int height) : plant_(std::move(plant)), width_(width), height_(height) {
    for (const char* name : {"observe", "actuate"})
      if (!py::hasattr(plant_, name) || !PyCallable_Check(plant_.attr(name).ptr()))
        detail::fail("The plant must have observe() and actuate(velocity, dt) methods; ",
                     Py_TYPE(plant_.ptr())->tp_name, " has no ", name, "().");
    has_pose_error_ = py::hasattr(plant_, "pose_error");
  }
  Frame observe() override {
    py::gil_scoped_acquire gil;
    frame_ = plant_.attr("observe")();
    if (!py::isinstance<py::tuple>(frame_) || py::len(frame_) != 3)
      detail::fail("The plant's observe() must return a tuple (image, depth or None, z), got ",
                   Py_TYPE(frame_.ptr())->tp_name, py::isinstance<py::tuple>(frame_) ? " of another length" : "", ".");
    const auto t = py::reinterpret_borrow<py::tuple>(frame_);
    double z = 0;
    try {
      z = t[2].cast<double>();
    } catch (const py::cast_error&) {
      detail::fail("The plant's observe() must give z as a number (metres), got ", Py_TYPE(t[2].ptr())->tp_name, ".");
    }
    return frameOf(t[0], t[1], z, width_, height_);
  }

  void actuate(const Vector6d& v, double dt) override {
    py::gil_scoped_acquire gil;
    plant_.attr("actuate")(v, dt);
  }

  std::optional<PoseError> poseError() const override {
    if (!has_pose_error_) return std::nullopt;
    py::gil_scoped_acquire gil;
    const py::object e = plant_.attr("pose_error")();
    if (e.is_none()) return std::nullopt;
    if (py::isinstance<PoseError>(e)) return e.cast<PoseError>();
    try {
      const auto pair = e.cast<std::pair<double, double>>();
      return PoseError{pair.first, pair.second};
    } catch (const py::cast_error&) {
      detail::fail("The plant's pose_error() must return a PoseError, (translation_m, rotation_deg) or None, got ",
                   Py_TYPE(e.ptr())->tp_name, ".");
    }
  }

 private:
  py::object plant_;
  py::object frame_;
  int width_, height_;
  bool has_pose_error_ = false;
};

void bindRecords(py::module_& m) {
  py::class_<LoopOptions> o(m, "LoopOptions", "The loop's sampling time and success thresholds.");
  o.def(py::init<>(), "dt = 0.04 s (25 Hz); success below 1 mm and 0.1 deg.")
      .def_readwrite("dt", &LoopOptions::dt, "Sampling time, seconds: each velocity is applied this long.")
      .def_readwrite("success", &LoopOptions::success,
                     "PoseError thresholds below which a run whose plant knows its pose succeeds.")
      .def("validate", &LoopOptions::validate, "Raises ValueError naming the bad field.")
      .def("to_json", [](const LoopOptions& x) { return toPython(toJson(x)); }, "The options, as a dict.");
  copyable(o);

  py::class_<IterationRecord>(m, "IterationRecord", "One iteration of a run.")
      .def_readonly("iteration", &IterationRecord::iteration, "0-based.")
      .def_readonly("time_s", &IterationRecord::time_s, "iteration * dt.")
      .def_property_readonly(
          "velocity", [](const IterationRecord& r) { return Vector6d(r.velocity); },
          "The velocity sent (zero at the final step).")
      .def_readonly("feature_error", &IterationRecord::feature_error, "The stage's feature error.")
      .def_readonly("translation_error_m", &IterationRecord::translation_error_m,
                    "True translation error, m (-1 when the plant does not know it).")
      .def_readonly("rotation_error_deg", &IterationRecord::rotation_error_deg,
                    "True rotation error, deg (-1 when the plant does not know it).")
      .def_readonly("step_ms", &IterationRecord::step_ms, "Time of the servo step, ms.")
      .def_readonly("stage", &IterationRecord::stage, "The stage that evaluated the frame.")
      .def_readonly("status", &IterationRecord::status, "The step's status.");

  py::class_<ServoSummary>(m, "ServoSummary", "A run: how it ended, its errors and its records.")
      .def_readonly("success", &ServoSummary::success,
                    "Below LoopOptions.success on the true pose when the plant knows it; else converged or stalled.")
      .def_readonly("pose_known", &ServoSummary::pose_known, "Whether the plant reported its pose error.")
      .def_readonly("iterations", &ServoSummary::iterations, "Steps taken.")
      .def_readonly("termination", &ServoSummary::termination, "The final status.")
      .def_readonly("message", &ServoSummary::message, "The final status's sentence.")
      .def_readonly("switch_iterations", &ServoSummary::switch_iterations, "Iterations at which stages began.")
      .def_readonly("initial_error", &ServoSummary::initial_error, "PoseError at the start.")
      .def_readonly("final_error", &ServoSummary::final_error, "PoseError at the end.")
      .def_readonly("mean_step_ms", &ServoSummary::mean_step_ms, "Mean servo step time, ms.")
      .def_readonly("wall_time_s", &ServoSummary::wall_time_s, "The run's wall time, s.")
      .def_readonly("records", &ServoSummary::records, "The IterationRecord of every iteration (a new list).")
      .def(
          "trajectory",
          [](const ServoSummary& s) {
            const auto n = static_cast<Eigen::Index>(s.records.size());
            Eigen::VectorXd time(n), error(n), t(n), r(n), ms(n);
            Eigen::VectorXi iteration(n), stage(n);
            Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> v(n, 6);
            py::list status;
            for (Eigen::Index i = 0; i < n; ++i) {
              const IterationRecord& rec = s.records[static_cast<std::size_t>(i)];
              iteration(i) = rec.iteration;
              time(i) = rec.time_s;
              v.row(i) = rec.velocity.transpose();
              error(i) = rec.feature_error;
              t(i) = rec.translation_error_m;
              r(i) = rec.rotation_error_deg;
              ms(i) = rec.step_ms;
              stage(i) = rec.stage;
              status.append(toString(rec.status));
            }
            py::dict d;
            d["iteration"] = iteration;
            d["time_s"] = time;
            d["velocity"] = v;
            d["feature_error"] = error;
            d["translation_error_m"] = t;
            d["rotation_error_deg"] = r;
            d["step_ms"] = ms;
            d["stage"] = stage;
            d["status"] = status;
            return d;
          },
          "The records as columns: a dict of NumPy arrays (velocity is N x 6) and the list of statuses, for "
          "plotting.")
      .def("brief_report", &ServoSummary::briefReport, "One line: success, iterations, final errors, time per frame.")
      .def("to_json", [](const ServoSummary& s) { return toPython(toJson(s)); }, "The summary without its records, as a dict.")
      .def(
          "trajectory_csv", [](const ServoSummary& s) { return trajectoryCsv(s); },
          "One CSV row per iteration, as histvs servo writes trajectory.csv.")
      .def("__repr__", [](const ServoSummary& s) { return "ServoSummary(" + s.briefReport() + ")"; });
}

}  // namespace

ProgressCallback progressOf(py::handle progress) {
  if (progress.is_none()) return {};
  // The callback outlives no call it is given to: a borrowed handle is enough.
  return [progress](const IterationRecord& r) {
    py::gil_scoped_acquire gil;
    progress(r);
  };
}

void bindLoop(py::module_& m) {
  bindRecords(m);
  // The C++ plants' base (servo_loop.hpp): not made from Python; the
  // simulator's SimulatedPlant derives from it.
  py::class_<Plant>(m, "_NativePlant", "A plant written in C++ (histvs::Plant).");
  m.def(
      "run_servo",
      [](py::object plant, PyServo& servo, const LoopOptions& options, py::handle progress) {
        const ProgressCallback cb = progressOf(progress);
        if (py::isinstance<Plant>(plant)) {
          auto& p = plant.cast<Plant&>();
          py::gil_scoped_release nogil;
          return runServo(p, servo.servo, options, cb);
        }
        PythonPlant p(plant, servo.width, servo.height);
        py::gil_scoped_release nogil;
        return runServo(p, servo.servo, options, cb);
      },
      py::arg("plant"), py::arg("servo"), py::arg("options") = LoopOptions{}, py::arg("progress") = py::none(),
      "Runs the servo (its desired frame set) from its current state until it stops: observe, step, actuate. "
      "The plant is a histvs.SimulatedPlant or a Python object with observe() -> (image, depth or None, z), "
      "actuate(velocity, dt) and optionally pose_error() -> PoseError, (translation_m, rotation_deg) or None. "
      "progress(record), if given, is called after each iteration. Returns the ServoSummary; exceptions from "
      "the plant propagate.");
}

}  // namespace histvs::python
