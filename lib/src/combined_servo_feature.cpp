#include "histvs/combined_servo_feature.hpp"

#include <algorithm>
#include <cmath>

#include "histvs/error.hpp"
#include "histvs/method.hpp"
#include "histvs/names.hpp"

namespace histvs {

FeatureOptions featureOptions(StageKind kind) {
  switch (kind) {
    case StageKind::histogram:
      return HistogramServoOptions{};
    case StageKind::photometric:
      return PhotometricServoOptions{};
    case StageKind::zncc:
      return ZnccServoOptions{};
    case StageKind::orientation:
      return OrientationServoOptions{};
    case StageKind::mutual_information:
      return MutualInformationServoOptions{};
    case StageKind::colour:
      return ColourServoOptions{};
    case StageKind::combined:
      detail::fail("A combined stage cannot contain another combined stage.");
  }
  detail::fail("No stage kind has the value ", static_cast<int>(kind), ".");
}

std::vector<StageKind> CombinedServoOptions::kinds() const {
  std::vector<StageKind> k;
  for (const FeatureOptions& f : features) k.push_back(kindOf(f));
  return k;
}

void CombinedServoOptions::validate() const {
  if (features.size() < 2)
    detail::fail("A combined stage stacks two or more features, got ", features.size(), ".");
  for (std::size_t i = 0; i < features.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (features[j].index() == features[i].index())
        detail::fail("A combined stage has each feature once; '", toString(kindOf(features[i])), "' appears twice.");
  toString(weighting);
}

CombinedServoFeature::CombinedServoFeature(std::vector<std::unique_ptr<ServoFeature>> features,
                                           FeatureWeighting weighting)
    : features_(std::move(features)), weighting_(weighting), weights_(features_.size(), 1.0) {
  if (features_.size() < 2) detail::fail("A combined feature needs two or more features, got ", features_.size(), ".");
  for (const auto& f : features_)
    if (!f) detail::fail("A combined feature's features must not be null.");
  toString(weighting_);
}

ServoFeature& CombinedServoFeature::feature(int i) {
  if (i < 0 || i >= static_cast<int>(features_.size()))
    detail::fail("Feature ", i, " does not exist; the combined feature has 0..", features_.size() - 1, ".");
  return *features_[static_cast<std::size_t>(i)];
}

std::string CombinedServoFeature::name() const {
  std::string n;
  for (const auto& f : features_) {
    if (!n.empty()) n += '+';
    n += f->name();
  }
  return n;
}

void CombinedServoFeature::setDesired(const Frame& desired) {
  for (auto& f : features_) f->setDesired(desired);
  if (weighting_ == FeatureWeighting::desired_trace) {
    // Each feature's curvature at the goal, where its error is zero and its
    // Gauss-Newton Hessian is what the law will see near the end.
    for (std::size_t i = 0; i < features_.size(); ++i) {
      const double trace = features_[i]->evaluate(desired).H.trace();
      if (!(std::isfinite(trace) && trace > 0))
        detail::fail("The ", features_[i]->name(), " feature has no curvature at the desired frame (trace of H ",
                     trace, "): it cannot be weighted by it.");
      weights_[i] = 1 / trace;
    }
  }
  has_desired_ = true;
}

NormalEquations CombinedServoFeature::evaluate(const Frame& current) {
  if (!has_desired_) detail::fail("The combined feature has no desired image: call setDesired first.");
  NormalEquations out;
  for (std::size_t i = 0; i < features_.size(); ++i) {
    const NormalEquations ne = features_[i]->evaluate(current);
    if (weighting_ == FeatureWeighting::residual_count) weights_[i] = ne.count > 0 ? 1.0 / ne.count : 0.0;
    const double w = weights_[i];
    out.H += w * ne.H;
    out.g += w * ne.g;
    out.sum_squared_error += w * ne.sum_squared_error;
    out.count += ne.count;
    out.feature_error += w * ne.feature_error;
  }
  return out;
}

}  // namespace histvs
