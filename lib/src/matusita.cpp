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

void binResiduals(const Eigen::MatrixXd& p, const Eigen::MatrixXd& ps, double eps, Eigen::VectorXd& e,
                  const RowsX6* dp, const Eigen::MatrixXd* pj, RowsX6* J) {
  if (p.rows() != ps.rows() || p.cols() != ps.cols())
    detail::fail("Cannot compare ", p.rows(), " windows x ", p.cols(), " bins with ", ps.rows(), " windows x ",
                 ps.cols(), " bins.");
  if (J && !dp) detail::fail("binResiduals: a Jacobian was asked for without the histograms' one.");
  const Eigen::Index n = p.rows(), bins = p.cols();
  e.resize(n * bins);
  if (J) J->resize(n * bins, 6);
  const Eigen::MatrixXd& at = pj ? *pj : p;
  for (Eigen::Index k = 0; k < n; ++k)
    for (Eigen::Index i = 0; i < bins; ++i) {
      const Eigen::Index r = k * bins + i;
      e(r) = std::sqrt(p(k, i) + eps) - std::sqrt(ps(k, i) + eps);
      if (J) J->row(r) = dp->row(r) / (2.0 * std::sqrt(at(k, i) + eps));
    }
}

void binResiduals(const HistogramGrid& current, const HistogramGrid& desired, Eigen::VectorXd& e, RowsX6* J,
                  const HistogramGrid* jacobian_from) {
  checkComparable(current, desired);
  const HistogramGrid& src = jacobian_from ? *jacobian_from : current;
  if (J) checkComparable(src, desired);
  binResiduals(current.histograms(), desired.histograms(), current.options().sqrt_epsilon, e,
               J ? &src.histogramJacobian() : nullptr, &src.histograms(), J);
}

}  // namespace histvs
