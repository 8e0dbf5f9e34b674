// Methods as values (method.hpp): the stages a servo runs, each with its
// feature's options and preprocessing, the law and the switch rule; the
// registry of named methods; and one stage's feature on its own
// (makeFeature), which is what a servo steps through.
#include <pybind11/stl_bind.h>

#include "bindings.hpp"
#include "fields.hpp"
#include "histvs/method_file.hpp"
#include "histvs/report.hpp"

namespace histvs::python {

namespace {

// A stage's or a combined part's options as the Python object of their
// struct, a reference into `parent` (editing it edits the stage).
template <class V>
py::object optionsObject(V& options, py::handle parent) {
  return std::visit(
      [&](auto& o) { return py::cast(&o, py::return_value_policy::reference_internal, parent); }, options);
}

// A feature's options from their Python object; none when it is no options struct of a feature.
std::optional<FeatureOptions> featureObject(py::handle h) {
  if (py::isinstance<HistogramServoOptions>(h)) return h.cast<HistogramServoOptions>();
  if (py::isinstance<PhotometricServoOptions>(h)) return h.cast<PhotometricServoOptions>();
  if (py::isinstance<ZnccServoOptions>(h)) return h.cast<ZnccServoOptions>();
  if (py::isinstance<OrientationServoOptions>(h)) return h.cast<OrientationServoOptions>();
  if (py::isinstance<MutualInformationServoOptions>(h)) return h.cast<MutualInformationServoOptions>();
  if (py::isinstance<ColourServoOptions>(h)) return h.cast<ColourServoOptions>();
  return std::nullopt;
}

// A combined stage's part: its options, or a kind's defaults from its name.
FeatureOptions featureFrom(py::handle h) {
  if (py::isinstance<py::str>(h)) return featureOptions(h.cast<StageKind>());
  if (std::optional<FeatureOptions> f = featureObject(h)) return *f;
  throw py::type_error("A combined stage's feature is a kind's name or its options (HistogramServoOptions, ...), got " +
                       py::repr(h).cast<std::string>() + ".");
}

// A stage's options: any kind's options struct (CombinedServoOptions too).
StageOptions stageOptionsFrom(py::handle h) {
  if (py::isinstance<CombinedServoOptions>(h)) return h.cast<CombinedServoOptions>();
  if (std::optional<FeatureOptions> f = featureObject(h))
    return std::visit([](auto&& o) -> StageOptions { return std::move(o); }, std::move(*f));
  throw py::type_error("A stage's options are one kind's options (HistogramServoOptions, ..., CombinedServoOptions), "
                       "got " + py::repr(h).cast<std::string>() + "; Stage(kind) takes a kind's name.");
}

// stage.<kind>: the stage's options of that kind, its own or a combined
// stage's part; ValueError when it runs none.
template <class T>
void kindProperty(py::class_<Stage>& s, const char* name) {
  static const std::string kind = toString(kindOf<T>());
  static const std::string doc = kind + " options: the stage's own when it is a " + kind +
                                 " stage, or its combined part's; ValueError when it runs none. Setting them "
                                 "replaces those options.";
  s.def_property(
      name, [](py::object self) { return py::cast(&self.cast<Stage&>().get<T>(), py::return_value_policy::reference_internal, self); },
      [](Stage& st, const T& o) { st.get<T>() = o; },
      doc.c_str());
}

void bindStageOptions(py::module_& m) {
  py::class_<DepthEdgeOptions> de(m, "DepthEdgeOptions",
                                  "How a stage prepares depth maps at occlusion edges and holes (docs/derivation.md "
                                  "[edge-owner-rule], [desired-edge-radius], [depth-holes]).");
  de.def(py::init<>(), "Edge radius 1, desired edge radius 6, edge ratio 1.05, hole radius 8.")
      .def("validate", &DepthEdgeOptions::validate, "Raises ValueError naming the first bad field.")
      .def("to_json", [](const DepthEdgeOptions& o) { return toPython(toJson(o)); }, "Every option, as a dict.");
  bindFields(de);
  copyable(de);

  py::class_<HistogramServoOptions> h(m, "HistogramServoOptions",
                                      "A histogram stage: its grid, its law and its depth (docs/derivation.md "
                                      "[l-rho], [bin-residuals]).");
  h.def(py::init<>(), "The kernel-form grid with the bin-residual law at constant depth.")
      .def("validate", &HistogramServoOptions::validate, "Raises ValueError naming the first bad field.")
      .def("to_json", [](const HistogramServoOptions& o) { return toPython(toJson(o)); }, "Every option, as a dict.");
  bindFields(h);
  copyable(h);

  py::class_<PhotometricServoOptions> p(m, "PhotometricServoOptions", "A photometric stage: its feature and depth.");
  p.def(py::init<>(), "ViSP's photometric feature at constant depth.")
      .def("validate", &PhotometricServoOptions::validate, "Raises ValueError naming the first bad field.")
      .def("to_json", [](const PhotometricServoOptions& o) { return toPython(toJson(o)); }, "Every option, as a dict.");
  bindFields(p);
  copyable(p);

  py::class_<ZnccServoOptions> z(m, "ZnccServoOptions",
                                 "A zero-mean normalised photometric stage per tile (docs/derivation.md [zncc-error]).");
  z.def(py::init<>(), "8 x 6 tiles, the 7-tap filter, a fitted plane removed per tile, constant depth.")
      .def("validate", &ZnccServoOptions::validate, "Raises ValueError naming the first bad field.")
      .def("to_json", [](const ZnccServoOptions& o) { return toPython(toJson(o)); }, "Every option, as a dict.");
  bindFields(z);
  copyable(z);

  py::class_<OrientationServoOptions> o(m, "OrientationServoOptions",
                                        "Gradient-orientation histograms per window (docs/derivation.md "
                                        "[orientation-histogram]).");
  o.def(py::init<>(), "5 x 5 cos2 windows, 12 angle bins, the kernel form, Sobel gradients, constant depth.")
      .def("validate", &OrientationServoOptions::validate, "Raises ValueError naming the first bad field.")
      .def("to_json", [](const OrientationServoOptions& x) { return toPython(toJson(x)); }, "Every option, as a dict.");
  bindFields(o);
  copyable(o);

  py::class_<MutualInformationOptions> mio(m, "MutualInformationOptions",
                                           "Mutual information of the current and desired images (Dame & Marchand, "
                                           "docs/peers.md).");
  mio.def(py::init<>(), "8 bins, cubic B-splines, the Hessian at the desired image, one window.")
      .def("validate", &MutualInformationOptions::validate, "Raises ValueError naming the first bad field.");
  bindFields(mio);
  copyable(mio);

  py::class_<MutualInformationServoOptions> mis(m, "MutualInformationServoOptions",
                                                "A mutual-information stage: its MI options and its depth.");
  mis.def(py::init<>(), "The default MutualInformationOptions at constant depth.")
      .def("validate", &MutualInformationServoOptions::validate, "Raises ValueError naming the first bad field.")
      .def("to_json", [](const MutualInformationServoOptions& x) { return toPython(toJson(x)); },
           "Every option, as a dict.");
  bindFields(mis);
  copyable(mis);

  py::class_<ColourServoOptions> c(m, "ColourServoOptions",
                                   "Colour or chromaticity histograms on the intensity windows (docs/derivation.md "
                                   "[colour-histograms]).");
  c.def(py::init<>(), "rg-chromaticity planes, each on the default grid (5 x 5 cos2 windows, 16 bins, kernel form).")
      .def("planes", &ColourServoOptions::planes, "3 for rgb, 2 for the chromaticity spaces.")
      .def("validate", &ColourServoOptions::validate, "Raises ValueError naming the first bad field.")
      .def("to_json", [](const ColourServoOptions& x) { return toPython(toJson(x)); }, "Every option, as a dict.");
  bindFields(c);
  copyable(c);

  py::class_<CombinedServoOptions> cb(m, "CombinedServoOptions",
                                      "Several features stacked in one stage, each with its own options "
                                      "(docs/derivation.md [combined-stage]).");
  cb.def(py::init<>(), "No features yet (two or more are needed), weighted by their curvature at the goal.")
      .def_property(
          "features",
          [](py::object self) {
            py::list out;
            for (FeatureOptions& f : self.cast<CombinedServoOptions&>().features) out.append(optionsObject(f, self));
            return out;
          },
          [](CombinedServoOptions& c, const py::iterable& parts) {
            std::vector<FeatureOptions> features;
            for (py::handle h : parts) features.push_back(featureFrom(h));
            c.features = std::move(features);
          },
          "The features' options, in order (each edits the stage); set it from options or kinds, e.g. "
          "['histogram', 'orientation'] for their defaults.")
      .def("kinds", &CombinedServoOptions::kinds, "The features' kinds, in order.")
      .def("validate", &CombinedServoOptions::validate, "Raises ValueError naming the first bad field.");
  bindFields(cb);
  copyable(cb);

  py::class_<Preprocessing> pre(m, "Preprocessing", "What a stage's images, desired and current, go through first.");
  pre.def(py::init<>(), "None.")
      .def("any", &Preprocessing::any, "Whether any preprocessing is on.")
      .def("validate", &Preprocessing::validate, "Raises ValueError naming the bad field.");
  bindFields(pre);
  copyable(pre);
}

void bindMethod(py::module_& m) {
  py::class_<Stage> s(m, "Stage",
                      "One stage of a method: the options of its feature (or of a combined stage's features), its "
                      "preprocessing and its own law.");
  s.def(py::init([](StageKind kind) { return Stage{kind}; }), py::arg("kind") = StageKind::histogram,
        "A stage of a kind ('histogram', 'photometric', 'zncc', 'orientation', 'mutual-information', 'colour', "
        "'combined') with default options.")
      .def(py::init([](const py::object& options) { return Stage{stageOptionsFrom(options)}; }), py::arg("options"),
           "A stage that runs these options (HistogramServoOptions, ..., CombinedServoOptions).")
      .def_property_readonly("kind", &Stage::kind, "The feature kind: histvs.spellings()['stage_kind'].")
      .def_property(
          "options", [](py::object self) { return optionsObject(self.cast<Stage&>().options, self); },
          [](Stage& st, py::handle options) { st.options = stageOptionsFrom(options); },
          "The options of the stage's kind (editing them edits the stage); setting options of another kind "
          "changes the kind.")
      .def("feature_kinds", &Stage::featureKinds, "The kinds it runs: its own, or a combined stage's features'.");
  kindProperty<HistogramServoOptions>(s, "histogram");
  kindProperty<PhotometricServoOptions>(s, "photometric");
  kindProperty<ZnccServoOptions>(s, "zncc");
  kindProperty<OrientationServoOptions>(s, "orientation");
  kindProperty<MutualInformationServoOptions>(s, "mutual_information");
  kindProperty<ColourServoOptions>(s, "colour");
  kindProperty<CombinedServoOptions>(s, "combined");
  s.def_readwrite("preprocessing", &Stage::preprocessing, "The stage's Preprocessing.")
      .def_readwrite("control", &Stage::control,
                     "This stage's ControlOptions in place of the method's, or None (histvs's finishing stages damp "
                     "with mu 1e-4).")
      .def("validate", &Stage::validate, "Raises ValueError naming the first bad field.")
      .def("name", &Stage::name, "'histogram', 'photometric', 'blurred histogram', 'normalised photometric', ...")
      .def("to_json", [](const Stage& st) { return toPython(toJson(st)); }, "Every option, as a dict.")
      .def("__repr__", [](const Stage& st) { return "Stage('" + st.name() + "')"; });
  copyable(s);

  py::bind_vector<std::vector<Stage>>(m, "StageList",
                                      "A method's stages, in the order they run; items are the stages themselves "
                                      "(editing one edits the method).");

  m.def("finishing_stage", &finishingStage, py::arg("kind"),
        "A finishing stage of histvs's methods ('photometric' or 'zncc'): its own law, with mu 1e-4.");
  m.def(
      "edit_laws",
      [](Method& method, const py::function& edit) {
        editLaws(method, [&](ControlOptions& c) { edit(py::cast(&c, py::return_value_policy::reference)); });
      },
      py::arg("method"), py::arg("edit"),
      "Calls edit(options) on every law of the method, its own and each stage's, to change them in place "
      "(e.g. the gain of every stage).");

  py::class_<SwitchRule> r(m, "SwitchRule",
                           "When the servo moves to the next stage: |v|/Z and |w| below these for `patience` "
                           "iterations (docs/derivation.md [switch-rule]).");
  r.def(py::init<>(), "0.002 1/s, 0.002 rad/s, 5 iterations.")
      .def("validate", &SwitchRule::validate, "Raises ValueError naming the bad field.")
      .def("to_json", [](const SwitchRule& r) { return toPython(toJson(r)); }, "Every option, as a dict.");
  bindFields(r);
  copyable(r);

  py::class_<Method> me(m, "Method", "A servo method as a value: stages, velocity law, switch rule (method.hpp).");
  me.def(py::init<>(), "histvs's default (kDefaultMethod): intensity and orientation histograms stacked, then the "
                       "photometric finish.")
      .def_readwrite("name", &Method::name, "The registry name it was built from, or 'custom'.")
      .def_readwrite("stages", &Method::stages, "The StageList, in the order the stages run.")
      .def_readwrite("control", &Method::control, "The ControlOptions of the velocity law.")
      .def_readwrite("switch_rule", &Method::switch_rule, "The SwitchRule between stages.")
      .def("validate", &Method::validate, "Raises ValueError naming the first bad field and its stage.")
      .def("stage_names", &Method::stageNames, "'histogram+photometric', from the stages' names.")
      .def("to_json", [](const Method& x) { return toPython(toJson(x)); }, "Every option of every stage, as a dict.")
      .def_static(
          "from_json", [](const py::object& d) { return methodFromJson(fromPython(d)); }, py::arg("json"),
          "The method a to_json() dict (or a run's summary's 'method') describes; each stage starts from its kind's "
          "defaults, so a dict may give only what it changes. Raises ValueError naming the first unknown key or bad "
          "value.")
      .def(
          "with_option",
          [](const Method& x, const std::string& place, const py::object& value) {
            // A Python value goes as its JSON; a str as a word, as the CLI's --set takes it.
            const std::string text =
                py::isinstance<py::str>(value) ? value.cast<std::string>() : fromPython(value).dump();
            return withOption(x, place, text);
          },
          py::arg("place"), py::arg("value"),
          "A copy with one option set by its place in to_json(): 'control.lambda', 'stages.2.bins' (stages counted "
          "from 1), 'stages.*.robust' (every stage that has it); what the CLI's --set does. Raises ValueError naming "
          "the place or the bad value.")
      .def(
          "describe_options",
          [](const Method& x) {
            py::list out;
            for (const OptionHelp& o : describeOptions(x))
              out.append(py::dict(py::arg("place") = o.place, py::arg("value") = toPython(nlohmann::json::parse(o.value)),
                                  py::arg("help") = o.help));
            return out;
          },
          "Every option of the method as {'place', 'value', 'help'}: its place for with_option (and the CLI's "
          "--set), its value, and what it does (histvs servo --list-options prints the same).")
      .def("__repr__", [](const Method& x) { return "Method('" + x.name + "': " + x.stageNames() + ")"; });
  copyable(me);

  m.def("method_names", &methodNames, "Every named method, in the order the documentation lists them.");
  m.def("method", &method, py::arg("name"), "A new Method of that name; raises ValueError listing the known names.");
  m.def("method_description", &methodDescription, py::arg("name"), "One sentence on a named method and when to pick it.");
  m.def("describe_methods", &describeMethods, "'  name: description' lines for every method.");
  // The method edits of method.hpp, in place, as histvs servo's options make them.
  m.def("set_depth_mode", &setDepthMode, py::arg("method"), py::arg("mode"),
        "Sets the depth mode ('constant', 'exact' or 'desired') of every stage of the method, in place.");
  m.def("set_depth_edge_radius", &setDepthEdgeRadius, py::arg("method"), py::arg("radius"),
        "Sets every feature's occlusion-edge radii (0 turns the rule off), in place.");
  m.def("set_gradient", &setGradient, py::arg("method"), py::arg("filter"),
        "Sets every feature's gradient filter, in place.");
  m.def("set_border", &setBorder, py::arg("method"), py::arg("border"), "Sets every feature's border, in place.");
  m.def("set_implementation", &setImplementation, py::arg("method"), py::arg("implementation"),
        "Sets every feature's kernels ('simd' or 'scalar'), in place.");
  m.def("set_interaction", &setInteraction, py::arg("method"), py::arg("at_desired"),
        "Where every feature that has the choice takes its interaction (True: at the desired image), in place.");
  m.def("set_threads", &setThreads, py::arg("method"), py::arg("threads"),
        "The threads of every feature that has them (intensity, colour, photometric), in place.");
  m.def("set_robust", &setRobust, py::arg("method"), py::arg("robust"),
        "Robust weights on or off in every feature that has them (all but mutual information), in place.");
  m.def("keep_only", &keepOnly, py::arg("method"), py::arg("kind"),
        "Keeps only the stages of that kind (a default one if there is none), in place.");
  m.def("set_finish", &setFinish, py::arg("method"), py::arg("kind"),
        "The finishing stage: None drops the photometric and zncc stages after the first; 'photometric' or 'zncc' "
        "makes the last finishing stage that kind, or appends one. In place.");
  m.def("set_coarse", &setCoarse, py::arg("method"), py::arg("sigma"),
        "A first histogram stage on images blurred with sigma (px) before the unblurred one; 0 removes it. In place.");
  m.def("combine_first", &combineFirst, py::arg("method"), py::arg("kinds"),
        "The first stage becomes a combined stage of these kinds, keeping the options of a kind it ran. In place.");
}

// One stage's feature with the size it was built for.
struct PyFeature {
  std::unique_ptr<ServoFeature> feature;
  int width, height;
};

void bindFeature(py::module_& m) {
  py::class_<PyFeature>(m, "Feature",
                        "One stage's feature (histvs.make_feature): the goal from the desired frame, then the "
                        "normal equations of each current frame.")
      .def(
          "set_desired",
          [](PyFeature& f, py::handle image, py::handle depth, double z, py::handle colour) {
            const Frame fr = frameOf(image, depth, z, f.width, f.height, colour);
            py::gil_scoped_release nogil;
            f.feature->setDesired(fr);
          },
          py::arg("image"), py::arg("depth") = py::none(), py::arg("z") = 1.0, py::arg("colour") = py::none(),
          "Keeps what it needs of the desired frame (copies): the arrays may change afterwards. colour: the R, G, "
          "B planes (three uint8 arrays, or one (3, height, width) array), which the colour stage reads.")
      .def(
          "evaluate",
          [](PyFeature& f, py::handle image, py::handle depth, double z, py::handle colour) {
            const Frame fr = frameOf(image, depth, z, f.width, f.height, colour);
            py::gil_scoped_release nogil;
            return f.feature->evaluate(fr);
          },
          py::arg("image"), py::arg("depth") = py::none(), py::arg("z") = 1.0, py::arg("colour") = py::none(),
          "The NormalEquations at the current frame, with the feature error.")
      .def_property_readonly(
          "name", [](const PyFeature& f) { return f.feature->name(); }, "'histogram', 'photometric', ...")
      .def_readonly("width", &PyFeature::width, "Image width, pixels.")
      .def_readonly("height", &PyFeature::height, "Image height, pixels.");

  m.def(
      "make_feature",
      [](const Stage& stage, const CameraParameters& camera, int width, int height) {
        return PyFeature{makeFeature(stage, camera, width, height), width, height};
      },
      py::arg("stage"), py::arg("camera") = CameraParameters{}, py::arg("width") = 320, py::arg("height") = 240,
      "The Feature a Stage asks for, at an image size and camera.");
}

}  // namespace

void bindMethods(py::module_& m) {
  bindStageOptions(m);
  bindMethod(m);
  bindFeature(m);
}

}  // namespace histvs::python
