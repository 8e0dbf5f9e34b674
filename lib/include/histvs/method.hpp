#pragma once
// A servo method as a value: the stages a servo runs one after the other,
// the velocity law, and the rule that moves it from one stage to the next.
// A coarse stage brings the camera into the next stage's basin, the last
// reaches its precision: histvs's default is the histogram law, then the
// photometric law. The named methods (methodNames()) are what the CLI, the
// studies and the bindings call by name; a Method is also an ordinary
// struct to build or edit by hand.
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <utility>
#include <variant>
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/control_law.hpp"
#include "histvs/names.hpp"
#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"

namespace histvs {

// One stage of a method: the options of the feature it runs (or of the
// features a combined stage stacks), what its images go through first, and
// its own law if it has one. A stage holds its own kind's options only.
struct Stage {
  // A histogram stage with the default options.
  Stage() = default;
  // A stage of that kind with its default options (a combined stage stacks
  // nothing until its features are given).
  explicit Stage(StageKind kind);
  // A stage that runs these options: Stage{ZnccServoOptions{}}, ...
  Stage(StageOptions options) : options(std::move(options)) {}

  StageOptions options;
  // What the stage's images, desired and current, go through first.
  Preprocessing preprocessing;
  // This stage's velocity law in place of the method's (Method::control):
  // histvs's finishing stages damp less than its histogram stages.
  std::optional<ControlOptions> control;

  StageKind kind() const { return static_cast<StageKind>(options.index()); }
  // The options of kind T that the stage runs, its own or its combined
  // stage's part of that kind; nullptr when it runs none.
  template <class T>
  T* find();
  template <class T>
  const T* find() const;
  // The same; throws InvalidArgument naming the stage and the kind when it runs none.
  template <class T>
  T& get();
  template <class T>
  const T& get() const;
  // The kinds of the features it runs: its own, or a combined stage's parts'.
  std::vector<StageKind> featureKinds() const;

  void validate() const;
  // "histogram", "photometric", "blurred histogram", "normalised photometric", ...
  std::string name() const;
};

// Calls f(options) on the options of every feature the stage runs (its own,
// or each of a combined stage's parts), as their own struct: f is generic.
template <class S, class F>
void forEachFeature(S& stage, F&& f) {
  if (auto* c = std::get_if<CombinedServoOptions>(&stage.options)) {
    for (auto& part : c->features) std::visit(f, part);
  } else {
    std::visit(
        [&](auto& o) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(o)>, CombinedServoOptions>) f(o);
        },
        stage.options);
  }
}

// When the servo moves to the next stage (docs/derivation.md [switch-rule]):
// once |v_translation| / Z and |v_rotation| have stayed below these (1/s and
// rad/s) for `patience` consecutive iterations, or when a stopping rule
// fires before the last stage (the velocity settled, or the feature error
// stalled), whichever comes first. Image information only: never the true
// pose, which a robot does not know.
struct SwitchRule {
  double translation = 0.002;
  double rotation = 0.002;
  int patience = 5;
  void validate() const;
};

// The first stage of histvs's default method: intensity and
// gradient-orientation histograms stacked in one stage (each weighted by its
// curvature at the goal; the orientation histograms break the intensity
// histograms' false minima), with its own law damped as steepest descent at
// first (adaptive LM damping from mu 1) so that the first steps follow the
// error's slope rather than a Gauss-Newton step from far away
// (docs/basin.md).
Stage stackedHistogramStage();
// A finishing stage of histvs's methods (photometric or zncc): its own law
// with the method's gain and less damping (mu 1e-4) than the histogram
// stages', for the weakly observed motions a photometric error resolves
// near the goal (docs/real-robot.md).
Stage finishingStage(StageKind kind);

// The method Method{} is, and what the presets, the CLI and the bindings
// run unless told otherwise.
inline constexpr const char* kDefaultMethod = "histogram-orientation-photometric";

struct Method {
  // The registry name it was built from, or "custom".
  std::string name = kDefaultMethod;
  // Default: histvs's own method, intensity and orientation histograms
  // stacked (kernel form, cos^2 windows, bin residuals), then the
  // photometric finish.
  std::vector<Stage> stages{stackedHistogramStage(), finishingStage(StageKind::photometric)};
  ControlOptions control;
  SwitchRule switch_rule;

  // Throws InvalidArgument naming the first bad field (and its stage).
  void validate() const;
  // "histogram+photometric", from the stages' names.
  std::string stageNames() const;
};

// Every named method, in the order the documentation lists them:
// photometric, paper, bins-spline, bins-kernel, kernel-photometric,
// coarse-to-fine, robust, robust-normalized, kernel-photometric-adaptive,
// the mutual-information peer and its variants (mi, ...), then the colour
// methods (colour-photometric, chromaticity-zncc, ...).
std::vector<std::string> methodNames();
// The method of that name; throws InvalidArgument listing the known names.
Method method(const std::string& name);
// One sentence on what a named method is and when to pick it.
std::string methodDescription(const std::string& name);
// "  name: description" lines for every method, for help texts.
std::string describeMethods();

// Applies `edit` to every law of the method: its own and each stage's (Stage::control).
void editLaws(Method& m, const std::function<void(ControlOptions&)>& edit);
// Whether a stage, or any stage of a method, reads the frames' colour planes
// (a colour stage, or a combined stage that stacks one): such a method needs
// a colour camera (Frame::colour).
bool needsColour(const Stage& stage);
bool needsColour(const Method& m);

// Method edits: the rules behind histvs servo's options (docs/usage.md),
// for any program. Those that set one kind's options throw InvalidArgument
// when no stage runs that kind: an edit that changes nothing is a mistake.

// Calls f(T&) on the options of kind T in every stage that runs that kind
// (its own or a combined stage's part); `what` names the edit in the error.
template <class T, class F>
void editFeatures(Method& m, const std::string& what, F&& f);
// Calls f on the histogram grid of every intensity and colour feature (the
// windows and bins they share).
void editGrids(Method& m, const std::string& what, const std::function<void(HistogramGridOptions&)>& f);

// Every feature of every stage: its depth mode; its occlusion-edge radii
// (DepthEdgeOptions::edge_radius and desired_edge_radius; 0 turns the rule
// off); its gradient filter; its border; its kernels.
void setDepthMode(Method& m, DepthMode mode);
void setDepthEdgeRadius(Method& m, int radius);
void setGradient(Method& m, GradientFilter filter);
void setBorder(Method& m, int border);
void setImplementation(Method& m, Implementation implementation);
// Every feature that has the option: where its interaction is taken (all
// but mutual information); its threads (intensity, colour, photometric);
// its robust weights (all but mutual information).
void setInteraction(Method& m, bool at_desired);
void setThreads(Method& m, int threads);
void setRobust(Method& m, bool robust);

// The method keeps only its stages of that kind (one default stage of it
// when it has none); named "custom".
void keepOnly(Method& m, StageKind kind);
// The finishing stages (photometric or zncc) after the first are dropped
// (none); or the last stage, when it finishes, runs that kind (with its
// defaults if it ran the other; its preprocessing and law kept), else
// finishingStage(kind) is appended. kind must be photometric or zncc.
void setFinish(Method& m, std::optional<StageKind> kind);
// A first histogram stage on images blurred with sigma (px) before the
// unblurred one, as coarse-to-fine; sigma 0 removes it.
void setCoarse(Method& m, double sigma);
// The first stage becomes a combined stage of these kinds (two or more),
// keeping the options of a kind it already ran and its preprocessing and law.
void combineFirst(Method& m, const std::vector<StageKind>& kinds);

// The feature a stage asks for, at an image size and camera.
std::unique_ptr<ServoFeature> makeFeature(const Stage& stage, const CameraParameters& camera, int width, int height);

// Stage's templates.
template <class T>
const T* Stage::find() const {
  if (const T* own = std::get_if<T>(&options)) return own;
  if constexpr (!std::is_same_v<T, CombinedServoOptions>) {
    if (const auto* c = std::get_if<CombinedServoOptions>(&options))
      for (const FeatureOptions& part : c->features)
        if (const T* p = std::get_if<T>(&part)) return p;
  }
  return nullptr;
}
template <class T>
T* Stage::find() {
  return const_cast<T*>(static_cast<const Stage&>(*this).find<T>());
}
namespace detail {
[[noreturn]] void failNoFeature(const Stage& stage, StageKind kind);
[[noreturn]] void failNoStage(const Method& m, const std::string& what, StageKind kind);
}  // namespace detail
template <class T>
const T& Stage::get() const {
  if (const T* p = find<T>()) return *p;
  detail::failNoFeature(*this, kindOf<T>());
}
template <class T>
T& Stage::get() {
  if (T* p = find<T>()) return *p;
  detail::failNoFeature(*this, kindOf<T>());
}

template <class T, class F>
void editFeatures(Method& m, const std::string& what, F&& f) {
  bool any = false;
  for (Stage& s : m.stages)
    if (T* o = s.find<T>()) {
      f(*o);
      any = true;
    }
  if (!any) detail::failNoStage(m, what, kindOf<T>());
}

}  // namespace histvs
