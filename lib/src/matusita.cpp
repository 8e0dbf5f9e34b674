#include "histvs/matusita.hpp"

#include <cmath>

#include "histvs/error.hpp"

namespace histvs {

void checkComparable(const HistogramGrid& current, const HistogramGrid& desired) {
  if (!current.computed()) detail::fail("The current histogram grid has not been computed.");
  if (!desired.computed()) detail::fail("The desired histogram grid has not been computed.");
  if (current.windowCount() != desired.windowCount() || current.bins() != desired.bins())
    detail::fail("Cannot compare a grid of ", current.windowCount(), " windows x ", current.bins(), " bins with one of ",
                 desired.windowCount(), " windows x ", desired.bins(), " bins.");
}

void matusita(const HistogramGrid& current, const HistogramGrid& desired, Eigen::VectorXd& rho, RowsX6* L) {
  checkComparable(current, desired);
  const int n = current.windowCount(), bins = current.bins();
  const double eps = current.options().sqrt_epsilon;
  const auto& p = current.histograms();
  const auto& ps = desired.histograms();
  const auto& dp = current.histogramJacobian();
  rho.resize(n);
  if (L) L->setZero(n, 6);
  for (int k = 0; k < n; ++k) {
    double r = 0;
    for (int i = 0; i < bins; ++i) {
      const double a = std::sqrt(p(k, i) + eps), b = std::sqrt(ps(k, i) + eps);
      r += (a - b) * (a - b);
      if (L) L->row(k) += (1.0 - b / a) * dp.row(static_cast<Eigen::Index>(k) * bins + i);
    }
    rho(k) = r;
  }
}

void binResiduals(const HistogramGrid& current, const HistogramGrid& desired, Eigen::VectorXd& e, RowsX6* J,
                  const HistogramGrid* jacobian_from) {
  checkComparable(current, desired);
  const HistogramGrid& src = jacobian_from ? *jacobian_from : current;
  if (J) checkComparable(src, desired);
  const int n = current.windowCount(), bins = current.bins();
  const double eps = current.options().sqrt_epsilon;
  const auto& p = current.histograms();
  const auto& ps = desired.histograms();
  e.resize(static_cast<Eigen::Index>(n) * bins);
  if (J) J->resize(static_cast<Eigen::Index>(n) * bins, 6);
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < bins; ++i) {
      const Eigen::Index r = static_cast<Eigen::Index>(k) * bins + i;
      e(r) = std::sqrt(p(k, i) + eps) - std::sqrt(ps(k, i) + eps);
      if (J) J->row(r) = src.histogramJacobian().row(r) / (2.0 * std::sqrt(src.histograms()(k, i) + eps));
    }
}

}  // namespace histvs
