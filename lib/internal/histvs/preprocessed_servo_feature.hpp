#pragma once
// A feature that sees both images, desired and current, through the same
// preprocessing:
// - a Gaussian pre-filter: the coarse stage of coarse-to-fine servoing (the
//   paper's s. IV-5). Smoothing widens the basin of an image-based feature
//   (the error changes more slowly with the pose) at the cost of precision,
//   which unfiltered stages after it recover (method.hpp);
// - an intensity normalisation: an affine remap that sends each image's 5th
//   and 95th grey-level percentiles to 32 and 224, which undoes a global
//   change of exposure (gain and offset) and, being a percentile, barely
//   moves when an occluder enters. Neither the histograms nor the
//   photometric error are invariant to lighting without it;
// - with the normalisation, light tracking: a change of light during the
//   run, fitted frame to frame on a grid of cells, is undone before the
//   normalisation, whose remap is the first frame's for the whole run, so
//   that a shadow or an occluder, alone or with the change, moves it no
//   more (docs/derivation.md [light-tracking]).
#include <cstdint>
#include <memory>
#include <vector>

#include "histvs/servo_feature.hpp"
#include "histvs/stage_options.hpp"

namespace histvs {

namespace detail {
class LightTracker;
}

class PreprocessedServoFeature : public ServoFeature {
 public:
  PreprocessedServoFeature(std::unique_ptr<ServoFeature> inner, const Preprocessing& preprocessing, int width,
                           int height);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current) override;
  ~PreprocessedServoFeature() override;
  std::string name() const override;

 private:
  // Blurs `frame` into `buffer` when asked; returns the frame seeing it.
  Frame filtered(const Frame& frame, std::vector<std::uint8_t>& buffer);

  std::unique_ptr<ServoFeature> inner_;
  Preprocessing pre_;
  int width_, height_;
  std::vector<float> taps_, scratch_;
  std::vector<std::uint8_t> desired_, current_;
  std::unique_ptr<detail::LightTracker> tracker_;
  double reference_gain_ = 1, reference_offset_ = 0;  // the first frame's remap, kept
  std::vector<double> column_u_;  // each column's position in [-1, 1] for the light's gradient
};

}  // namespace histvs
