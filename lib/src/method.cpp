#include "histvs/method.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/colour_servo_feature.hpp"
#include "histvs/combined_servo_feature.hpp"
#include "histvs/error.hpp"
#include "histvs/histogram_servo_feature.hpp"
#include "histvs/mutual_information_servo_feature.hpp"
#include "histvs/orientation_servo_feature.hpp"
#include "histvs/photometric_servo_feature.hpp"
#include "histvs/preprocessed_servo_feature.hpp"
#include "histvs/zncc_servo_feature.hpp"
#include "option_fields.hpp"

namespace histvs {

Stage::Stage(StageKind kind) {
  if (kind == StageKind::combined)
    options = CombinedServoOptions{};
  else
    std::visit([&](auto&& o) { options = std::move(o); }, featureOptions(kind));
}

std::vector<StageKind> Stage::featureKinds() const {
  if (const auto* c = std::get_if<CombinedServoOptions>(&options)) return c->kinds();
  return {kind()};
}

namespace {

// Blurring and normalisation act on the grey image; the colour planes would pass through untouched.
void checkColourPreprocessing(StageKind kind, const Preprocessing& p) {
  if (kind == StageKind::colour && p.any())
    detail::fail("A colour stage takes no preprocessing (blur_sigma ", p.blur_sigma, ", normalize ",
                 p.normalize ? "true" : "false", "): it acts on the grey image only.");
}

}  // namespace

void Stage::validate() const {
  if (const auto* c = std::get_if<CombinedServoOptions>(&options)) {
    c->validate();
    for (const FeatureOptions& part : c->features) {
      try {
        std::visit([](const auto& o) { o.validate(); }, part);
        checkColourPreprocessing(kindOf(part), preprocessing);
      } catch (const InvalidArgument& e) {
        detail::fail("Its ", toString(kindOf(part)), " feature: ", e.what());
      }
    }
  } else {
    std::visit([](const auto& o) { o.validate(); }, options);
    checkColourPreprocessing(kind(), preprocessing);
  }
  preprocessing.validate();
  if (control) control->validate();
}

std::string Stage::name() const {
  std::string n = toString(kind());
  if (const auto* c = std::get_if<CombinedServoOptions>(&options)) {
    for (std::size_t i = 0; i < c->features.size(); ++i) {
      n += i == 0 ? ' ' : '&';
      n += toString(kindOf(c->features[i]));
    }
  }
  if (preprocessing.normalize) n = "normalised " + n;
  if (preprocessing.track_light) n = "light-tracked " + n;
  if (preprocessing.blur_sigma > 0) n = "blurred " + n;
  return n;
}

namespace detail {

void failNoFeature(const Stage& stage, StageKind kind) {
  fail("The ", stage.name(), " stage runs no ", toString(kind), " feature.");
}

void failNoStage(const Method& m, const std::string& what, StageKind kind) {
  fail(what, " sets the ", toString(kind), " stages; method ", m.name, " (", m.stageNames(), ") has none.");
}

}  // namespace detail

void SwitchRule::validate() const { fields::checkRanges(*this); }

void Method::validate() const {
  if (stages.empty()) detail::fail("Method '", name, "' has no stage; a method needs at least one.");
  for (std::size_t i = 0; i < stages.size(); ++i) {
    try {
      stages[i].validate();
    } catch (const InvalidArgument& e) {
      detail::fail("Method '", name, "', stage ", i + 1, " (", stages[i].name(), "): ", e.what());
    }
  }
  control.validate();
  switch_rule.validate();
}

std::string Method::stageNames() const {
  std::string n;
  for (const Stage& s : stages) {
    if (!n.empty()) n += '+';
    n += s.name();
  }
  return n;
}

Stage stackedHistogramStage() {
  Stage s{CombinedServoOptions{{HistogramServoOptions{}, OrientationServoOptions{}}}};
  s.control = ControlOptions{};
  s.control->mu = 1;
  s.control->adaptive_mu = true;
  s.control->mu_min = 1e-3;
  s.control->mu_max = 10;
  return s;
}

Stage finishingStage(StageKind kind) {
  Stage s{kind};
  s.control = ControlOptions{};
  s.control->mu = 1e-4;
  return s;
}

namespace {

// The paper's law: LM with lambda 25 (lambda dt = 1 at 25 Hz) and mu 1e-3.
constexpr double kPaperLambda = 25.0;

Stage histogramStage(WindowShape window, JacobianForm form, HistogramLaw law) {
  HistogramServoOptions h;
  h.window = window;
  h.jacobian = form;
  h.law = law;
  return Stage{h};
}

Method histogramOnly(const char* name, WindowShape window, JacobianForm form, HistogramLaw law) {
  Method m;
  m.name = name;
  m.stages = {histogramStage(window, form, law)};
  return m;
}

// The paper's own choices, with its gain.
Method paperLaw(const char* name, WindowShape window, JacobianForm form, HistogramLaw law) {
  Method m = histogramOnly(name, window, form, law);
  m.control.lambda = kPaperLambda;
  return m;
}

Method kernelPhotometric() {
  Method m;
  m.name = "kernel-photometric";
  m.stages = {Stage{StageKind::histogram}, finishingStage(StageKind::photometric)};
  return m;
}

// Mutual-information servoing (Dame & Marchand, T-RO 2011): one MI stage and
// the Newton step v = -lambda H^-1 G (docs/derivation.md [mi-newton]).
Method mutualInformation(const char* name) {
  Method m;
  m.name = name;
  m.stages = {Stage{StageKind::mutual_information}};
  m.control.law = ControlLaw::gauss_newton;
  m.control.lambda = kPaperLambda;
  return m;
}

// The first stage on images blurred with sigma 3 px and the LM step
// (docs/peers.md section 3 says why MI needs both).
Method miCoarseToFine(const char* name) {
  Method m = mutualInformation(name);
  m.control.law = ControlLaw::levenberg_marquardt;
  m.control.mu = 0.01;
  Stage coarse = m.stages[0];
  coarse.preprocessing.blur_sigma = 3;
  m.stages.insert(m.stages.begin(), coarse);
  return m;
}

// A colour stage in the space given, then `finish`.
Method colourThen(const char* name, ColourSpace space, StageKind finish) {
  Method m;
  m.name = name;
  ColourServoOptions colour;
  colour.space = space;
  m.stages = {Stage{colour}, finishingStage(finish)};
  return m;
}

// One combined stage of `parts`, then `finish`.
Method combinedThen(const char* name, std::vector<FeatureOptions> parts, StageKind finish) {
  Method m;
  m.name = name;
  m.stages = {Stage{CombinedServoOptions{std::move(parts)}}, finishingStage(finish)};
  return m;
}

// Gradient-orientation histograms, then the ZNCC finish.
Method orientationZncc(const char* name) {
  Method m;
  m.name = name;
  m.stages = {Stage{StageKind::orientation}, finishingStage(StageKind::zncc)};
  return m;
}

Method robust() {
  Method m = kernelPhotometric();
  m.name = "robust";
  m.stages[0].get<HistogramServoOptions>().robust = true;
  m.stages[1].get<PhotometricServoOptions>().robust = true;
  return m;
}

struct Entry {
  const char* name;
  const char* description;
  Method (*make)();
};

// The descriptions say what each method is and what it is for; the
// measurements behind them are in docs/robustness.md and docs/interaction.md.
const Entry kMethods[] = {
    {"photometric",
     "ViSP's photometric servo (LM, lambda 30, mu 0.01 then 1e-4 from iteration 90, L at the desired image): the "
     "reference peer; precise, with a narrow basin",
     [] {
       Method m;
       m.name = "photometric";
       m.stages = {Stage{StageKind::photometric}};
       m.control.lambda = 30;
       m.control.mu = 0.01;
       m.control.mu_switch_iteration = 90;
       m.control.mu_final = 1e-4;
       return m;
     }},
    {"paper",
     "The paper: Gaussian-weighted cells, spline-form Jacobian, the rho law, LM lambda 25 mu 1e-3; for "
     "reproducing the paper",
     [] { return paperLaw("paper", WindowShape::gaussian, JacobianForm::spline, HistogramLaw::rho); }},
    {"bins-spline",
     "Bin-residual law with the paper's spline-form Jacobian (Gaussian-weighted cells): isolates the law from the "
     "Jacobian",
     [] { return paperLaw("bins-spline", WindowShape::gaussian, JacobianForm::spline, HistogramLaw::bins); }},
    {"bins-kernel",
     "Bin-residual law with the kernel-gradient Jacobian on cos^2 windows, no finish: sub-millimetre precision "
     "from the intensity histograms alone",
     [] { return histogramOnly("bins-kernel", WindowShape::cos2, JacobianForm::kernel, HistogramLaw::bins); }},
    {"kernel-photometric",
     "bins-kernel, then the photometric finishing stage: the intensity histograms alone, for a static, evenly lit "
     "scene",
     kernelPhotometric},
    {"coarse-to-fine",
     "kernel-photometric after a first histogram stage on images Gaussian-filtered with sigma 3 px (the paper's "
     "s. IV-5)",
     [] {
       Method m = kernelPhotometric();
       m.name = "coarse-to-fine";
       Stage coarse = m.stages[0];
       coarse.preprocessing.blur_sigma = 3;
       m.stages.insert(m.stages.begin(), coarse);
       return m;
     }},
    {"robust",
     "kernel-photometric with robust weights (Tukey) on histogram windows and on photometric pixels: for scenes "
     "where something occludes the view",
     robust},
    {"robust-normalized",
     "robust, on intensity-normalised images (5th/95th percentiles to 32/224) at every stage: for a global change "
     "of exposure",
     [] {
       Method m = robust();
       m.name = "robust-normalized";
       for (Stage& s : m.stages) s.preprocessing.normalize = true;
       return m;
     }},
    {"normalized-zncc",
     "robust histogram stage on intensity-normalised images, then the zero-mean normalised photometric finish per "
     "tile: for lighting that changes during the run",
     [] {
       Method m = robust();
       m.name = "normalized-zncc";
       m.stages[0].preprocessing.normalize = true;
       m.stages[1] = finishingStage(StageKind::zncc);
       return m;
     }},
    {"orientation-zncc",
     "gradient-orientation histograms (kernel form), then the zero-mean normalised photometric finish per tile: "
     "nothing in it compares raw grey levels, for lighting that changes during the run",
     [] { return orientationZncc("orientation-zncc"); }},
    {"robust-orientation-zncc",
     "orientation-zncc with robust weights (Tukey) on the orientation windows and on the ZNCC tiles: for a world "
     "that brings an occluder and a change of light at once",
     [] {
       Method m = orientationZncc("robust-orientation-zncc");
       m.stages[0].get<OrientationServoOptions>().robust = true;
       m.stages[1].get<ZnccServoOptions>().robust = true;
       return m;
     }},
    {"robust-histogram-orientation-zncc",
     "the default's stacked intensity and orientation stage with robust weights on both, on intensity-normalised "
     "images whose changes of light are tracked frame to frame, then the robust ZNCC finish, coarse (4 x 3 tiles on "
     "images blurred by 2 px) then fine at half the gain: for a world that brings occluders, shadows and changes of "
     "light together",
     [] {
       Method m;
       m.name = "robust-histogram-orientation-zncc";
       // docs/robustness.md: a shadow holds the stacked stage 3 to 7 cm off
       // the goal, beyond the 8 x 6 tiles' basin; larger tiles on a blurred
       // image close it, and the fine finish at half the gain averages the
       // sensor noise down to the precise threshold.
       Stage coarse = finishingStage(StageKind::zncc);
       coarse.get<ZnccServoOptions>().tiles_x = 4;
       coarse.get<ZnccServoOptions>().tiles_y = 3;
       coarse.preprocessing.blur_sigma = 2;
       Stage fine = finishingStage(StageKind::zncc);
       fine.control->lambda = 0.5 * m.control.lambda;
       m.stages = {m.stages[0], coarse, fine};
       setRobust(m, true);
       m.stages[0].preprocessing.normalize = true;
       m.stages[0].preprocessing.track_light = true;
       return m;
     }},
    {"kernel-photometric-adaptive", "kernel-photometric with adaptive LM damping starting at mu 0.1",
     [] {
       Method m = kernelPhotometric();
       m.name = "kernel-photometric-adaptive";
       m.control.mu = 0.1;
       m.control.adaptive_mu = true;
       m.stages[1].control.reset();  // the finish adapts its damping too
       return m;
     }},
    {"mi",
     "Mutual-information servoing as in Dame & Marchand's T-RO 2011, a peer: joint histogram of 8 bins with cubic "
     "B-splines, Newton step with the Hessian taken at the desired image",
     [] { return mutualInformation("mi"); }},
    {"mi-coarse-to-fine",
     "mi with the LM-damped step (mu 0.01), first on images Gaussian-filtered with sigma 3 px, then on the images "
     "themselves: the MI peer with a basin wide enough to compare (MI's answer to exposure changes)",
     [] { return miCoarseToFine("mi-coarse-to-fine"); }},
    {"mi-grid", "mi-coarse-to-fine with the MI of each of 3 x 3 cos^2 windows summed: slower, and finer at the end",
     [] {
       Method m = miCoarseToFine("mi-grid");
       editFeatures<MutualInformationServoOptions>(m, "mi-grid", [](MutualInformationServoOptions& o) {
         o.grid_x = o.grid_y = 3;
         o.window = WindowShape::cos2;
       });
       return m;
     }},
    {"colour-photometric",
     "per-channel colour histograms (R, G, B on the same windows, kernel form), then the photometric finish on the "
     "grey image: kernel-photometric for a colour camera",
     [] { return colourThen("colour-photometric", ColourSpace::rgb, StageKind::photometric); }},
    {"chromaticity-photometric",
     "rg-chromaticity histograms (kernel form), then the photometric finish: a coarse stage that a gain on the "
     "light leaves alone",
     [] { return colourThen("chromaticity-photometric", ColourSpace::rg_chromaticity, StageKind::photometric); }},
    {"chromaticity-zncc",
     "rg-chromaticity histograms (kernel form), then the zero-mean normalised photometric finish per tile: for a "
     "colour camera under lighting that changes during the run",
     [] { return colourThen("chromaticity-zncc", ColourSpace::rg_chromaticity, StageKind::zncc); }},
    {"histogram-orientation-photometric",
     "intensity and gradient-orientation histograms stacked in one stage (each weighted by its curvature at the "
     "goal, adaptive damping from mu 1), then the photometric finish: histvs's default, the widest basin, for a "
     "static, evenly lit scene",
     [] { return Method{}; }},
    {"chromaticity-orientation-zncc",
     "rg-chromaticity and gradient-orientation histograms stacked in one stage (each weighted by its curvature at "
     "the goal), then the zero-mean normalised finish: nothing in it follows a gain of the light",
     [] {
       ColourServoOptions colour;
       colour.space = ColourSpace::rg_chromaticity;
       return combinedThen("chromaticity-orientation-zncc", {colour, OrientationServoOptions{}}, StageKind::zncc);
     }},
    {"hue-zncc",
     "hue-saturation histograms (kernel form), then the zero-mean normalised photometric finish per tile: the "
     "chromaticity form that also ignores an offset of the light",
     [] { return colourThen("hue-zncc", ColourSpace::hue_saturation, StageKind::zncc); }},
};

const Entry& entry(const std::string& name) {
  for (const Entry& e : kMethods)
    if (name == e.name) return e;
  std::string known;
  for (const Entry& e : kMethods) {
    if (!known.empty()) known += ", ";
    known += e.name;
  }
  detail::fail("Unknown method '", name, "'; known methods: ", known, ".");
}

}  // namespace

std::vector<std::string> methodNames() {
  std::vector<std::string> out;
  for (const Entry& e : kMethods) out.emplace_back(e.name);
  return out;
}

Method method(const std::string& name) { return entry(name).make(); }

std::string methodDescription(const std::string& name) { return entry(name).description; }

std::string describeMethods() {
  std::string s;
  for (const Entry& e : kMethods) s += std::string("  ") + e.name + ": " + e.description + "\n";
  return s;
}

void editLaws(Method& m, const std::function<void(ControlOptions&)>& edit) {
  edit(m.control);
  for (Stage& s : m.stages)
    if (s.control) edit(*s.control);
}

bool needsColour(const Stage& s) {
  const std::vector<StageKind> kinds = s.featureKinds();
  return std::find(kinds.begin(), kinds.end(), StageKind::colour) != kinds.end();
}

bool needsColour(const Method& m) {
  return std::any_of(m.stages.begin(), m.stages.end(), [](const Stage& s) { return needsColour(s); });
}

void editGrids(Method& m, const std::string& what, const std::function<void(HistogramGridOptions&)>& f) {
  bool any = false;
  for (Stage& s : m.stages)
    forEachFeature(s, [&](auto& o) {
      using T = std::decay_t<decltype(o)>;
      if constexpr (std::is_same_v<T, HistogramServoOptions> || std::is_same_v<T, ColourServoOptions>) {
        f(o);
        any = true;
      }
    });
  if (!any)
    detail::fail(what, " sets the histogram and colour stages; method ", m.name, " (", m.stageNames(),
                 ") has none.");
}

namespace {

// Calls f on every feature of every stage.
template <class F>
void everyFeature(Method& m, F&& f) {
  for (Stage& s : m.stages) forEachFeature(s, f);
}

bool finishing(const Stage& s) { return s.kind() == StageKind::photometric || s.kind() == StageKind::zncc; }

}  // namespace

// The fields every kind has are its ImagePassOptions' and DepthOptions';
// those only some kinds have (interaction_at_desired, threads, robust) are
// spelled the same in each, and left alone in a kind without them.
void setDepthMode(Method& m, DepthMode mode) {
  everyFeature(m, [&](DepthOptions& o) { o.depth = mode; });
}

void setDepthEdgeRadius(Method& m, int radius) {
  everyFeature(m, [&](DepthOptions& o) { o.depth_edges.edge_radius = o.depth_edges.desired_edge_radius = radius; });
}

void setGradient(Method& m, GradientFilter filter) {
  everyFeature(m, [&](ImagePassOptions& o) { o.gradient = filter; });
}

void setBorder(Method& m, int border) {
  everyFeature(m, [&](ImagePassOptions& o) { o.border = border; });
}

void setImplementation(Method& m, Implementation implementation) {
  everyFeature(m, [&](ImagePassOptions& o) { o.implementation = implementation; });
}

void setInteraction(Method& m, bool at_desired) {
  everyFeature(m, [&](auto& o) {
    if constexpr (requires { o.interaction_at_desired; }) o.interaction_at_desired = at_desired;
  });
}

void setThreads(Method& m, int threads) {
  everyFeature(m, [&](auto& o) {
    if constexpr (requires { o.threads; }) o.threads = threads;
  });
}

void setRobust(Method& m, bool robust) {
  everyFeature(m, [&](auto& o) {
    if constexpr (requires { o.robust; }) o.robust = robust;
  });
}

void keepOnly(Method& m, StageKind kind) {
  std::vector<Stage> kept;
  for (const Stage& s : m.stages)
    if (s.kind() == kind) kept.push_back(s);
  if (kept.empty()) kept.emplace_back(kind);
  m.stages = kept;
  m.name = "custom";
}

void setFinish(Method& m, std::optional<StageKind> kind) {
  std::vector<Stage>& st = m.stages;
  if (!kind) {
    while (st.size() > 1 && finishing(st.back())) st.pop_back();
  } else if (*kind == StageKind::photometric || *kind == StageKind::zncc) {
    if (st.size() > 1 && finishing(st.back())) {
      if (st.back().kind() != *kind) st.back().options = Stage(*kind).options;
    } else {
      st.push_back(finishingStage(*kind));
    }
  } else {
    detail::fail("A finishing stage is photometric or zncc, got ", toString(*kind), ".");
  }
  m.name = "custom";
}

void setCoarse(Method& m, double sigma) {
  if (!(std::isfinite(sigma) && sigma >= 0))
    detail::fail("The coarse stage's blur sigma must be finite and non-negative (px; 0 removes the stage), got ",
                 sigma, ".");
  std::vector<Stage>& st = m.stages;
  const bool has = st.size() > 1 && st[0].kind() == StageKind::histogram && st[0].preprocessing.blur_sigma > 0;
  if (sigma == 0) {
    if (has) st.erase(st.begin());
  } else if (has) {
    st[0].preprocessing.blur_sigma = sigma;
  } else {
    if (st[0].kind() != StageKind::histogram)
      detail::fail("A coarse stage prefilters a histogram stage; method ", m.name, " (", m.stageNames(),
                   ") starts with a ", toString(st[0].kind()), " stage.");
    Stage coarse = st[0];
    coarse.preprocessing.blur_sigma = sigma;
    st.insert(st.begin(), coarse);
  }
  m.name = "custom";
}

void combineFirst(Method& m, const std::vector<StageKind>& kinds) {
  Stage& first = m.stages.front();
  CombinedServoOptions c;
  if (const auto* was = std::get_if<CombinedServoOptions>(&first.options)) c.weighting = was->weighting;
  for (StageKind k : kinds) {
    if (k == StageKind::combined) detail::fail("A combined stage cannot contain another combined stage.");
    // The options of that kind the stage ran, else the kind's defaults.
    FeatureOptions part = featureOptions(k);
    std::visit(
        [&](auto& o) {
          if (const auto* had = first.find<std::decay_t<decltype(o)>>()) o = *had;
        },
        part);
    c.features.push_back(std::move(part));
  }
  first.options = std::move(c);
  m.name = "custom";
}

std::unique_ptr<ServoFeature> makeFeature(const Stage& stage, const CameraParameters& camera, int width, int height) {
  stage.validate();
  std::unique_ptr<ServoFeature> f;
  if (const auto* c = std::get_if<CombinedServoOptions>(&stage.options)) {
    // The parts see the frame as the stage does: preprocessing wraps the whole.
    std::vector<std::unique_ptr<ServoFeature>> parts;
    for (const FeatureOptions& part : c->features)
      parts.push_back(std::visit([&](const auto& o) { return makeFeature(Stage{o}, camera, width, height); }, part));
    f = std::make_unique<CombinedServoFeature>(std::move(parts), c->weighting);
  } else {
    f = std::visit(
        [&](const auto& o) -> std::unique_ptr<ServoFeature> {
          using T = std::decay_t<decltype(o)>;
          if constexpr (std::is_same_v<T, HistogramServoOptions>)
            return std::make_unique<HistogramServoFeature>(o, camera, width, height);
          else if constexpr (std::is_same_v<T, PhotometricServoOptions>)
            return std::make_unique<PhotometricServoFeature>(o, camera, width, height);
          else if constexpr (std::is_same_v<T, ZnccServoOptions>)
            return std::make_unique<ZnccServoFeature>(o, camera, width, height);
          else if constexpr (std::is_same_v<T, OrientationServoOptions>)
            return std::make_unique<OrientationServoFeature>(o, camera, width, height);
          else if constexpr (std::is_same_v<T, MutualInformationServoOptions>)
            return std::make_unique<MutualInformationServoFeature>(o, camera, width, height);
          else if constexpr (std::is_same_v<T, ColourServoOptions>)
            return std::make_unique<ColourServoFeature>(o, camera, width, height);
          else
            return nullptr;  // combined, taken above
        },
        stage.options);
  }
  if (stage.preprocessing.any())
    f = std::make_unique<PreprocessedServoFeature>(std::move(f), stage.preprocessing, width, height);
  return f;
}

}  // namespace histvs
