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

namespace histvs {

void Stage::validate() const {
  switch (kind) {
    case StageKind::histogram:
      histogram.validate();
      break;
    case StageKind::photometric:
      photometric.validate();
      break;
    case StageKind::zncc:
      zncc.validate();
      break;
    case StageKind::orientation:
      orientation.validate();
      break;
    case StageKind::mutual_information:
      mutual_information.validate();
      break;
    case StageKind::combined:
      combined.validate();
      for (StageKind k : combined.features) {
        Stage part = *this;
        part.kind = k;
        try {
          part.validate();
        } catch (const InvalidArgument& e) {
          detail::fail("Its ", toString(k), " feature: ", e.what());
        }
      }
      break;
    case StageKind::colour:
      colour.validate();
      // Blurring and normalisation act on the grey image; the colour planes would pass through untouched.
      if (preprocessing.any())
        detail::fail("A colour stage takes no preprocessing (blur_sigma ", preprocessing.blur_sigma, ", normalize ",
                     preprocessing.normalize ? "true" : "false", "): it acts on the grey image only.");
      break;
  }
  preprocessing.validate();
  if (control) control->validate();
}

std::string Stage::name() const {
  std::string n = toString(kind);
  if (kind == StageKind::combined) {
    for (std::size_t i = 0; i < combined.features.size(); ++i) {
      n += i == 0 ? ' ' : '&';
      n += toString(combined.features[i]);
    }
  }
  if (preprocessing.normalize) n = "normalised " + n;
  if (preprocessing.track_light) n = "light-tracked " + n;
  if (preprocessing.blur_sigma > 0) n = "blurred " + n;
  return n;
}

void SwitchRule::validate() const {
  if (!(std::isfinite(translation) && translation >= 0))
    detail::fail("Switch threshold on translation must be finite and non-negative, got ", translation, ".");
  if (!(std::isfinite(rotation) && rotation >= 0))
    detail::fail("Switch threshold on rotation must be finite and non-negative, got ", rotation, ".");
  if (patience < 1) detail::fail("Switch patience must be at least 1, got ", patience, ".");
}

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
  Stage s{StageKind::combined};
  s.combined.features = {StageKind::histogram, StageKind::orientation};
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
  Stage s{StageKind::histogram};
  s.histogram.grid.window = window;
  s.histogram.grid.jacobian = form;
  s.histogram.law = law;
  return s;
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
  Stage colour{StageKind::colour};
  colour.colour.space = space;
  m.stages = {colour, finishingStage(finish)};
  return m;
}

// One combined stage of `parts` (each with its default options, colour
// planes in `space`), then `finish`.
Method combinedThen(const char* name, std::vector<StageKind> parts, ColourSpace space, StageKind finish) {
  Method m;
  m.name = name;
  Stage combined{StageKind::combined};
  combined.combined.features = std::move(parts);
  combined.colour.space = space;
  m.stages = {combined, finishingStage(finish)};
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
  m.stages[0].histogram.robust = true;
  m.stages[1].photometric.robust = true;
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
       m.stages[0].orientation.robust = true;
       m.stages[1].zncc.robust = true;
       return m;
     }},
    {"robust-histogram-orientation-zncc",
     "the default's stacked intensity and orientation stage with robust weights on both, on intensity-normalised "
     "images whose changes of light are tracked frame to frame, then the robust ZNCC finish: for a world that brings "
     "occluders, shadows and changes of light together",
     [] {
       Method m;
       m.name = "robust-histogram-orientation-zncc";
       m.stages[0].histogram.robust = m.stages[0].orientation.robust = true;
       m.stages[0].preprocessing.normalize = true;
       m.stages[0].preprocessing.track_light = true;
       m.stages[1] = finishingStage(StageKind::zncc);
       m.stages[1].zncc.robust = true;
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
       for (Stage& s : m.stages) {
         s.mutual_information.mi.grid_x = s.mutual_information.mi.grid_y = 3;
         s.mutual_information.mi.window = WindowShape::cos2;
       }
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
       return combinedThen("chromaticity-orientation-zncc", {StageKind::colour, StageKind::orientation},
                           ColourSpace::rg_chromaticity, StageKind::zncc);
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
  if (s.kind == StageKind::colour) return true;
  if (s.kind != StageKind::combined) return false;
  return std::find(s.combined.features.begin(), s.combined.features.end(), StageKind::colour) !=
         s.combined.features.end();
}

bool needsColour(const Method& m) {
  return std::any_of(m.stages.begin(), m.stages.end(), [](const Stage& s) { return needsColour(s); });
}

void setDepthMode(Method& m, DepthMode mode) {
  for (Stage& s : m.stages)
    s.histogram.depth = s.photometric.depth = s.zncc.depth = s.orientation.depth = s.mutual_information.depth =
        s.colour.depth = mode;
}

void setDepthEdgeRadius(Method& m, int radius) {
  for (Stage& s : m.stages)
    for (DepthEdgeOptions* e : {&s.histogram.depth_edges, &s.photometric.depth_edges, &s.zncc.depth_edges,
                                &s.orientation.depth_edges, &s.mutual_information.depth_edges, &s.colour.depth_edges})
      e->edge_radius = e->desired_edge_radius = radius;
}

std::unique_ptr<ServoFeature> makeFeature(const Stage& stage, const CameraParameters& camera, int width, int height) {
  stage.validate();
  std::unique_ptr<ServoFeature> f;
  switch (stage.kind) {
    case StageKind::histogram:
      f = std::make_unique<HistogramServoFeature>(stage.histogram, camera, width, height);
      break;
    case StageKind::photometric:
      f = std::make_unique<PhotometricServoFeature>(stage.photometric, camera, width, height);
      break;
    case StageKind::zncc:
      f = std::make_unique<ZnccServoFeature>(stage.zncc, camera, width, height);
      break;
    case StageKind::orientation:
      f = std::make_unique<OrientationServoFeature>(stage.orientation, camera, width, height);
      break;
    case StageKind::mutual_information:
      f = std::make_unique<MutualInformationServoFeature>(stage.mutual_information, camera, width, height);
      break;
    case StageKind::colour:
      f = std::make_unique<ColourServoFeature>(stage.colour, camera, width, height);
      break;
    case StageKind::combined: {
      // The parts see the frame as the stage does: preprocessing wraps the whole.
      std::vector<std::unique_ptr<ServoFeature>> parts;
      for (StageKind k : stage.combined.features) {
        Stage part = stage;
        part.kind = k;
        part.preprocessing = {};
        parts.push_back(makeFeature(part, camera, width, height));
      }
      f = std::make_unique<CombinedServoFeature>(std::move(parts), stage.combined.weighting);
      break;
    }
  }
  if (stage.preprocessing.any())
    f = std::make_unique<PreprocessedServoFeature>(std::move(f), stage.preprocessing, width, height);
  return f;
}

}  // namespace histvs
