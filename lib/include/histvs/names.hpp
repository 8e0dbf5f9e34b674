#pragma once
// One spelling for every value of every enum of the library: the same word
// in reports, on the command line, in study files and in the Python module.
// toString gives it; parse<E> reads it back and throws InvalidArgument
// listing the known spellings; names<E> lists them, in declaration order.
#include <string>
#include <vector>

namespace histvs {

namespace kernels {
enum class GradientFilter : int;
enum class JacobianForm : int;
}  // namespace kernels

enum class WindowShape : int;
enum class HistogramLaw : int;
enum class ControlLaw : int;
enum class DepthMode : int;
enum class Implementation : int;
enum class StageKind : int;
enum class ColourSpace : int;
enum class FeatureWeighting : int;
enum class MiHessian : int;
enum class MiHessianForm : int;
enum class ServoStatus : int;

std::string toString(kernels::GradientFilter v);
std::string toString(kernels::JacobianForm v);
std::string toString(WindowShape v);
std::string toString(HistogramLaw v);
std::string toString(ControlLaw v);
std::string toString(DepthMode v);
std::string toString(Implementation v);
std::string toString(StageKind v);
std::string toString(ColourSpace v);
std::string toString(FeatureWeighting v);
std::string toString(MiHessian v);
std::string toString(MiHessianForm v);
std::string toString(ServoStatus v);

// Defined for each enum above.
template <class E>
E parse(const std::string& text);
template <class E>
std::vector<std::string> names();

}  // namespace histvs
