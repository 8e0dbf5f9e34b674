#pragma once
// A feature that sees both images through a Gaussian pre-filter: the coarse
// phase of coarse-to-fine servoing (the paper's s. IV-5). Smoothing widens
// the basin of any image-based feature (the error changes more slowly with
// the pose) at the cost of precision, which the unfiltered stages after it
// recover (staged_servo_feature.hpp).
#include <cstdint>
#include <memory>
#include <vector>

#include "histvs/servo_feature.hpp"

namespace histvs {

class PrefilteredServoFeature : public ServoFeature {
 public:
  // sigma: the Gaussian's standard deviation in pixels, in (0, 20].
  PrefilteredServoFeature(std::unique_ptr<ServoFeature> inner, double sigma, int width, int height);

  void setDesired(const Frame& desired) override;
  NormalEquations evaluate(const Frame& current, int iteration) override;
  std::string name() const override;
  nlohmann::json describe() const override;
  double sigma() const { return sigma_; }

 private:
  Frame filtered(const Frame& frame, std::vector<std::uint8_t>& buffer);

  std::unique_ptr<ServoFeature> inner_;
  double sigma_;
  int width_, height_;
  std::vector<float> taps_, scratch_;
  std::vector<std::uint8_t> desired_, current_;
};

}  // namespace histvs
