#include "histvs/names.hpp"

#include <cstddef>

#include "histvs/control_law.hpp"
#include "histvs/depth_mode.hpp"
#include "histvs/error.hpp"
#include "histvs/histogram_servo_feature.hpp"
#include "histvs/stage_options.hpp"
#include "histvs/method.hpp"
#include "histvs/mutual_information.hpp"
#include "histvs/servo.hpp"

namespace histvs {

namespace {

template <class E>
struct Spelling {
  E value;
  const char* text;
};

// What the enum is called in error messages, and its spellings.
template <class E>
struct Table;

template <>
struct Table<kernels::GradientFilter> {
  static constexpr const char* what = "gradient filter";
  static constexpr Spelling<kernels::GradientFilter> rows[] = {{kernels::GradientFilter::central, "central"},
                                                               {kernels::GradientFilter::sobel, "sobel"},
                                                               {kernels::GradientFilter::visp7, "visp7"}};
};
template <>
struct Table<kernels::JacobianForm> {
  static constexpr const char* what = "Jacobian form";
  static constexpr Spelling<kernels::JacobianForm> rows[] = {{kernels::JacobianForm::spline, "spline"},
                                                             {kernels::JacobianForm::kernel, "kernel"}};
};
template <>
struct Table<WindowShape> {
  static constexpr const char* what = "window shape";
  static constexpr Spelling<WindowShape> rows[] = {
      {WindowShape::cell, "cell"}, {WindowShape::gaussian, "gaussian"}, {WindowShape::cos2, "cos2"}};
};
template <>
struct Table<HistogramLaw> {
  static constexpr const char* what = "histogram law";
  static constexpr Spelling<HistogramLaw> rows[] = {{HistogramLaw::rho, "rho"}, {HistogramLaw::bins, "bins"}};
};
template <>
struct Table<ControlLaw> {
  static constexpr const char* what = "control law";
  static constexpr Spelling<ControlLaw> rows[] = {{ControlLaw::gauss_newton, "gauss-newton"},
                                                  {ControlLaw::levenberg_marquardt, "levenberg-marquardt"}};
};
template <>
struct Table<DepthMode> {
  static constexpr const char* what = "depth mode";
  static constexpr Spelling<DepthMode> rows[] = {
      {DepthMode::constant, "constant"}, {DepthMode::exact, "exact"}, {DepthMode::desired, "desired"}};
};
template <>
struct Table<Implementation> {
  static constexpr const char* what = "implementation";
  static constexpr Spelling<Implementation> rows[] = {{Implementation::scalar, "scalar"},
                                                      {Implementation::simd, "simd"}};
};
template <>
struct Table<StageKind> {
  static constexpr const char* what = "stage kind";
  static constexpr Spelling<StageKind> rows[] = {{StageKind::histogram, "histogram"},
                                                 {StageKind::photometric, "photometric"},
                                                 {StageKind::zncc, "zncc"},
                                                 {StageKind::orientation, "orientation"},
                                                 {StageKind::mutual_information, "mutual-information"},
                                                 {StageKind::colour, "colour"},
                                                 {StageKind::combined, "combined"}};
};
template <>
struct Table<FeatureWeighting> {
  static constexpr const char* what = "feature weighting";
  static constexpr Spelling<FeatureWeighting> rows[] = {{FeatureWeighting::none, "none"},
                                                        {FeatureWeighting::residual_count, "residual-count"},
                                                        {FeatureWeighting::desired_trace, "desired-trace"}};
};
template <>
struct Table<ColourSpace> {
  static constexpr const char* what = "colour space";
  static constexpr Spelling<ColourSpace> rows[] = {{ColourSpace::rgb, "rgb"},
                                                   {ColourSpace::rg_chromaticity, "rg-chromaticity"},
                                                   {ColourSpace::hue_saturation, "hue-saturation"}};
};
template <>
struct Table<MiHessian> {
  static constexpr const char* what = "MI Hessian";
  static constexpr Spelling<MiHessian> rows[] = {{MiHessian::desired, "desired"}, {MiHessian::current, "current"}};
};
template <>
struct Table<MiHessianForm> {
  static constexpr const char* what = "MI Hessian form";
  static constexpr Spelling<MiHessianForm> rows[] = {{MiHessianForm::paper, "paper"}, {MiHessianForm::exact, "exact"}};
};
template <>
struct Table<ServoStatus> {
  static constexpr const char* what = "servo status";
  static constexpr Spelling<ServoStatus> rows[] = {
      {ServoStatus::running, "running"},       {ServoStatus::stage_switched, "stage-switched"},
      {ServoStatus::gain_lowered, "gain-lowered"}, {ServoStatus::converged, "converged"},
      {ServoStatus::stalled, "stalled"},       {ServoStatus::scene_lost, "scene-lost"},
      {ServoStatus::iteration_limit, "iteration-limit"}, {ServoStatus::failed, "failed"},
      {ServoStatus::oscillating, "oscillating"}, {ServoStatus::workspace_limit, "workspace-limit"},
      {ServoStatus::rolling, "rolling"}};
};

template <class E>
std::string spell(E v) {
  for (const auto& r : Table<E>::rows)
    if (r.value == v) return r.text;
  detail::fail("Invalid ", Table<E>::what, " value ", static_cast<int>(v), ".");
}

}  // namespace

template <class E>
std::vector<std::string> names() {
  std::vector<std::string> out;
  for (const auto& r : Table<E>::rows) out.emplace_back(r.text);
  return out;
}

template <class E>
E parse(const std::string& text) {
  for (const auto& r : Table<E>::rows)
    if (text == r.text) return r.value;
  std::string known;
  for (const auto& r : Table<E>::rows) {
    if (!known.empty()) known += ", ";
    known += r.text;
  }
  detail::fail("Unknown ", Table<E>::what, " '", text, "'; expected one of: ", known, ".");
}

#define HISTVS_ENUM_NAMES(E)                     \
  std::string toString(E v) { return spell(v); } \
  template E parse<E>(const std::string&);       \
  template std::vector<std::string> names<E>();

HISTVS_ENUM_NAMES(kernels::GradientFilter)
HISTVS_ENUM_NAMES(kernels::JacobianForm)
HISTVS_ENUM_NAMES(WindowShape)
HISTVS_ENUM_NAMES(HistogramLaw)
HISTVS_ENUM_NAMES(ControlLaw)
HISTVS_ENUM_NAMES(DepthMode)
HISTVS_ENUM_NAMES(Implementation)
HISTVS_ENUM_NAMES(StageKind)
HISTVS_ENUM_NAMES(ColourSpace)
HISTVS_ENUM_NAMES(FeatureWeighting)
HISTVS_ENUM_NAMES(MiHessian)
HISTVS_ENUM_NAMES(MiHessianForm)
HISTVS_ENUM_NAMES(ServoStatus)

#undef HISTVS_ENUM_NAMES

}  // namespace histvs
