// The Monte-Carlo studies from Python: the C++ study runner
// (study_runner.hpp) runs the compare and depth studies' jobs, spread over
// threads, resumable (runs.log) and shardable, with the GIL released. The
// folder gets what `histvs study compare|depth` writes (study.json,
// runs.log, results.csv, summary.json; no figures: scripts/plot_study.py
// draws them), so the CLI can resume or merge what Python started.
#include "sim_bindings.hpp"
#include "histvs_sim/files/atomic_file.hpp"
#include "histvs_sim/studies/compare_study.hpp"
#include "histvs_sim/studies/depth_study.hpp"
#include "histvs_sim/studies/study_folder.hpp"

namespace histvs::python {

namespace {

struct StudyResult {
  std::vector<sim::StudyRow> rows;
  nlohmann::json summary;
  int ran = 0, skipped = 0, failed = 0;
  bool interrupted = false;
  std::string out_dir;
};

py::list rowsToPython(const std::vector<sim::StudyRow>& rows) {
  py::list out;
  for (const sim::StudyRow& r : rows) {
    py::dict d;
    for (const auto& [k, v] : r) d[py::str(k)] = v;
    out.append(d);
  }
  return out;
}

sim::Shard shardOf(py::handle shard) {
  if (py::isinstance<py::str>(shard)) return sim::parseShard(shard.cast<std::string>());
  const auto kn = shard.cast<std::pair<int, int>>();
  return sim::parseShard(std::to_string(kn.first) + "/" + std::to_string(kn.second));
}

// What the CLI's study commands do with a folder: held by one writer, its
// study.json a rerun must match (so it resumes the same study), the runs,
// the summary.
StudyResult runIn(const nlohmann::json& definition, const std::vector<sim::StudyJob>& jobs,
                  const std::function<nlohmann::json(const std::vector<sim::StudyRow>&)>& summary,
                  const std::string& out_dir, int threads, const sim::Shard& shard, bool quiet, const std::string& label) {
  const sim::StudyFolder folder(out_dir, definition, "out_dir");
  sim::StudyOptions so;
  so.threads = threads;
  so.shard = shard;
  so.quiet = quiet;
  so.label = label;
  const sim::StudyOutcome out = sim::runStudy(folder, jobs, so);
  StudyResult r{out.rows, summary(out.rows), out.ran, out.skipped, out.failed, out.interrupted, out_dir};
  sim::writeFileAtomic(folder.path("summary.json"), r.summary.dump(2) + "\n");
  return r;
}

void bindOptions(py::module_& m) {
  py::class_<sim::SceneOverrides> so(m, "SceneOverrides",
                                     "The user's scene for a study, what histvs servo takes (scene_overrides.hpp): "
                                     "empty or zero fields keep the study's own.");
  so.def(py::init<>(), "Nothing overridden.")
      .def_readwrite("texture", &sim::SceneOverrides::texture, "A texture image file for the plane; '' keeps the study's.")
      .def_readwrite("scene", &sim::SceneOverrides::scene, "A YAML scene file for the ray caster; '' keeps the study's.")
      .def_readwrite("distance_m", &sim::SceneOverrides::distance_m,
                     "Desired camera to scene distance, m (study compare; 0 keeps the scenario's).")
      .def_readwrite("plane_width_m", &sim::SceneOverrides::plane_width_m, "The plane's width, m (0 keeps it).")
      .def_readwrite("plane_height_m", &sim::SceneOverrides::plane_height_m, "The plane's height, m (0 keeps it).")
      .def_readwrite("camera", &sim::SceneOverrides::camera, "A Camera, or None to keep the study's.")
      .def_readwrite("width", &sim::SceneOverrides::width, "Image width, pixels (0 keeps it).")
      .def_readwrite("height", &sim::SceneOverrides::height, "Image height, pixels (0 keeps it).")
      .def("validate", &sim::SceneOverrides::validate, "Raises ValueError naming the first bad field.");
  copyable(so);

  py::class_<sim::CompareOptions> c(m, "CompareOptions",
                                    "histvs study compare: methods side by side from the same random offsets, under "
                                    "each condition and offset scale (compare_study.hpp).");
  c.def(py::init<>(), "The CLI's defaults: visp-photometric, 50 draws, 5 cm / 5 deg.")
      .def_readwrite("scenario", &sim::CompareOptions::scenario, "The preset whose scene, camera and desired pose are used.")
      .def_readwrite("draws", &sim::CompareOptions::draws, "Random initial offsets.")
      .def_readwrite("colour", &sim::CompareOptions::colour, "Every run with a colour camera (Scene.colour).")
      .def_readwrite("robot", &sim::CompareOptions::robot,
                     "The RobotSetup of every run (delay, limits, what the servo is told, calibration errors).")
      .def_readwrite("seed", &sim::CompareOptions::seed, "Seed of the draws.")
      .def_readwrite("max_translation_m", &sim::CompareOptions::max_translation_m, "Translation uniform in a ball, m.")
      .def_readwrite("max_rotation_deg", &sim::CompareOptions::max_rotation_deg, "Rotation angle uniform up to this, deg.")
      .def_readwrite("methods", &sim::CompareOptions::methods,
                     "Method names (assign a new list); empty: the methods that fit the camera, as the CLI does "
                     "(histvs.default_methods(colour)).")
      .def_readwrite("custom_methods", &sim::CompareOptions::custom_methods,
                     "Methods of your own (assign a new list of Method), run after `methods` under their names, "
                     "which no named method may have; with `methods` empty, only they run.")
      .def_readwrite("max_iterations", &sim::CompareOptions::max_iterations, "Iteration limit per run.")
      .def_readwrite("workspace_radius_m", &sim::CompareOptions::workspace_radius_m,
                     "Each run's StopRules.workspace_radius, metres (0: none).")
      .def_readwrite("roll_search", &sim::CompareOptions::roll_search,
                     "Each run's StopRules.roll_search.tries (0: never; docs/derivation.md [roll-search]).")
      .def_readwrite("conditions", &sim::CompareOptions::conditions, "Condition names (assign a new list).")
      .def_readwrite("scales", &sim::CompareOptions::scales, "Offset scales (assign a new list).")
      .def_readwrite("offset_frame", &sim::CompareOptions::offset_frame, "'camera' (c*Mc) or 'object' (cMo, as ViSP).")
      .def_readwrite("draws_kind", &sim::CompareOptions::draws_kind,
                     "'ball' (offsets in a ball) or 'look-at' (draw_look_at; max_translation_m and max_rotation_deg "
                     "unused).")
      .def_readwrite("max_roll_deg", &sim::CompareOptions::max_roll_deg, "Look-at draws: roll uniform in +-this, deg.")
      .def_readwrite("overrides", &sim::CompareOptions::overrides,
                     "SceneOverrides: the user's texture, scene, distance, plane size, camera, image size.")
      .def("validate", &sim::CompareOptions::validate, "Raises ValueError with the CLI's sentence.")
      .def("to_json", [](const sim::CompareOptions& o) { return toPython(sim::toJson(o)); }, "The study.json definition.");
  copyable(c);

  py::class_<sim::DepthStudyOptions> d(m, "DepthStudyOptions",
                                       "histvs study depth: reliefs and boxes of growing height, depth modes x "
                                       "features (depth_study.hpp).");
  d.def(py::init<>(), "The CLI's defaults.")
      .def_readwrite("relief_ratios", &sim::DepthStudyOptions::relief_ratios, "Relief amplitudes over the mean depth.")
      .def_readwrite("object_ratios", &sim::DepthStudyOptions::object_ratios, "Box heights over the mean depth.")
      .def_readwrite("distance_m", &sim::DepthStudyOptions::distance_m, "Desired camera to mean plane, m.")
      .def_readwrite("relief_frequency_per_m", &sim::DepthStudyOptions::relief_frequency_per_m, "Relief cycles per metre.")
      .def_readwrite("draws", &sim::DepthStudyOptions::draws, "Random initial offsets per scene.")
      .def_readwrite("seed", &sim::DepthStudyOptions::seed, "Seed of the draws.")
      .def_readwrite("max_translation_m", &sim::DepthStudyOptions::max_translation_m, "m.")
      .def_readwrite("max_rotation_deg", &sim::DepthStudyOptions::max_rotation_deg, "deg.")
      .def_readwrite("modes", &sim::DepthStudyOptions::modes, "Depth modes: 'constant', 'exact', 'desired'.")
      .def_readwrite("features", &sim::DepthStudyOptions::features, "'histogram', 'photometric'.")
      .def_readwrite("max_iterations", &sim::DepthStudyOptions::max_iterations, "Iteration limit per run.")
      .def_readwrite("overrides", &sim::DepthStudyOptions::overrides,
                     "SceneOverrides: a scene file in place of the families, a texture for their planes and walls, "
                     "the camera, the image size.")
      .def("validate", &sim::DepthStudyOptions::validate, "Raises ValueError with the CLI's sentence.")
      .def("run_count", &sim::depthStudyRunCount, "Runs in the whole study.")
      .def("to_json", [](const sim::DepthStudyOptions& o) { return toPython(sim::toJson(o)); }, "The study.json definition.");
  copyable(d);

  py::class_<StudyResult>(m, "StudyResult", "What a study run returns.")
      .def_property_readonly(
          "rows", [](const StudyResult& r) { return rowsToPython(r.rows); },
          "Every finished row of this shard, sorted by run id: dicts of column -> the CSV's text.")
      .def_property_readonly(
          "summary", [](const StudyResult& r) { return toPython(r.summary); }, "summary.json, as a dict.")
      .def_readonly("ran", &StudyResult::ran, "Runs computed by this call.")
      .def_readonly("skipped", &StudyResult::skipped, "Runs already in runs.log (resumed).")
      .def_readonly("failed", &StudyResult::failed,
                    "Rows of runs that raised (stop_reason 'error', the sentence in their 'message').")
      .def_readonly("interrupted", &StudyResult::interrupted,
                    "Whether SIGINT or SIGTERM stopped it; the same call resumes.")
      .def_readonly("out_dir", &StudyResult::out_dir, "The study's folder.");
}

// The docstrings outlive the module's initialisation.
const std::string kStudyDoc =
    " into out_dir, the rows the CLI writes for the same options. threads runs in parallel (the rows do not "
    "depend on it); shard 'k/N' or (k, N) runs every N-th run; a rerun into the same folder skips the runs "
    "runs.log holds (and refuses a folder of a different study, or one another study is writing); a run that "
    "raises is recorded as failed and the study goes on; SIGINT/SIGTERM let running runs finish and "
    "return with interrupted set. quiet=False prints the progress line on stderr. The GIL is released.";

}  // namespace

void bindStudies(py::module_& m) {
  static const std::string compare_doc = "Runs a compare study" + kStudyDoc;
  static const std::string depth_doc = "Runs a depth study" + kStudyDoc;
  bindOptions(m);
  m.def(
      "run_compare",
      [](sim::CompareOptions o, const std::string& out_dir, int threads, py::handle shard, bool quiet) {
        const sim::Shard sh = shardOf(shard);
        py::gil_scoped_release nogil;
        if (o.methods.empty() && o.custom_methods.empty()) o.methods = sim::defaultMethods(o.colour);
        o.overrides = o.overrides.resolved();
        o.validate();
        return runIn(
            sim::toJson(o), sim::compareJobs(o), [o](const std::vector<sim::StudyRow>& rows) { return sim::compareSummary(rows, o); },
            out_dir, threads, sh, quiet, "study compare");
      },
      py::arg("options"), py::arg("out_dir"), py::arg("threads") = 2, py::arg("shard") = "1/1",
      py::arg("quiet") = true, compare_doc.c_str());
  m.def(
      "run_depth_study",
      [](sim::DepthStudyOptions o, const std::string& out_dir, int threads, py::handle shard, bool quiet) {
        const sim::Shard sh = shardOf(shard);
        py::gil_scoped_release nogil;
        o.overrides = o.overrides.resolved();
        o.validate();
        return runIn(
            sim::toJson(o), sim::depthStudyJobs(o),
            [o](const std::vector<sim::StudyRow>& rows) { return sim::depthStudySummary(rows, o); }, out_dir, threads,
            sh, quiet, "study depth");
      },
      py::arg("options"), py::arg("out_dir"), py::arg("threads") = 2, py::arg("shard") = "1/1",
      py::arg("quiet") = true, depth_doc.c_str());

  m.def("default_methods", &sim::defaultMethods, py::arg("colour") = false,
        "The methods a compare study runs when it names none: every method on a colour camera, the grey ones on "
        "a grey camera.");
  m.def("draw_offset", &sim::drawOffset, py::arg("seed"), py::arg("index"), py::arg("max_translation_m"),
        py::arg("max_rotation_deg"), "The initial offset c*Mc of a study's draw: (tx, ty, tz, theta-u), m and rad.");
  m.def("initial_offset", &sim::initialOffset, py::arg("draw"), py::arg("offset_frame"), py::arg("distance_m"),
        "The initial c*Mc of a draw in the offset frame ('camera' or 'object') for a desired camera at distance_m.");
  py::class_<sim::LookAtDraw>(m, "LookAtDraw", "A look-at draw (draw_look_at).")
      .def_readonly("position_m", &sim::LookAtDraw::position_m, "The camera centre in the scene frame, m.")
      .def_readonly("look_at_m", &sim::LookAtDraw::look_at_m, "The point of the plane z = 0 it looks at, m.")
      .def_readonly("roll_deg", &sim::LookAtDraw::roll_deg, "Its roll about the optical axis, deg.");
  m.def("draw_look_at", &sim::drawLookAt, py::arg("seed"), py::arg("index"), py::arg("distance_m"),
        py::arg("scale") = 1.0, py::arg("max_roll_deg") = 0.0,
        "A study's look-at draw about a desired camera distance_m before the scene (docs/basin.md).");
  m.def("look_at_offset", &sim::lookAtOffset, py::arg("draw"), py::arg("distance_m"),
        "The initial c*Mc of a look-at draw: (tx, ty, tz, theta-u), m and rad.");
  m.def(
      "read_rows", [](const std::string& path) { return rowsToPython(sim::readRows(path)); }, py::arg("path"),
      "The rows of a results.csv or runs.log, as dicts of column -> text.");
}

}  // namespace histvs::python
