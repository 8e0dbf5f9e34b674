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
#include <vector>

#include "histvs/camera.hpp"
#include "histvs/control_law.hpp"
#include "histvs/names.hpp"
#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"

namespace histvs {

enum class StageKind : int {
  histogram,           // the multiple-histogram feature (histogram_servo_feature.hpp)
  photometric,         // the photometric feature (photometric_servo_feature.hpp)
  zncc,                // the zero-mean normalised photometric feature per tile (zncc_servo_feature.hpp)
  orientation,         // gradient-orientation histograms per window (orientation_servo_feature.hpp)
  mutual_information,  // mutual-information servoing, a peer (mutual_information_servo_feature.hpp)
  colour,              // colour or chromaticity histograms per window (colour_servo_feature.hpp)
  combined,            // several of the above stacked in one stage (combined_servo_feature.hpp)
};

struct Stage {
  Stage() = default;
  explicit Stage(StageKind k) : kind(k) {}

  StageKind kind = StageKind::histogram;
  HistogramServoOptions histogram;                   // read when kind is histogram
  PhotometricServoOptions photometric;               // read when kind is photometric
  ZnccServoOptions zncc;                             // read when kind is zncc
  OrientationServoOptions orientation;               // read when kind is orientation
  MutualInformationServoOptions mutual_information;  // read when kind is mutual_information
  ColourServoOptions colour;                         // read when kind is colour
  // Read when kind is combined: which kinds it stacks (each with this
  // stage's options of that kind) and how they are weighted.
  CombinedServoOptions combined;
  // What the stage's images, desired and current, go through first.
  Preprocessing preprocessing;
  // This stage's velocity law in place of the method's (Method::control):
  // histvs's finishing stages damp less than its histogram stages.
  std::optional<ControlOptions> control;

  void validate() const;
  // "histogram", "photometric", "blurred histogram", "normalised photometric", ...
  std::string name() const;
};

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

// Sets the depth mode of every stage.
void setDepthMode(Method& m, DepthMode mode);
// Sets every stage's occlusion-edge radii (DepthEdgeOptions::edge_radius and
// desired_edge_radius; 0 turns the rule off).
void setDepthEdgeRadius(Method& m, int radius);

// The feature a stage asks for, at an image size and camera.
std::unique_ptr<ServoFeature> makeFeature(const Stage& stage, const CameraParameters& camera, int width, int height);

}  // namespace histvs
