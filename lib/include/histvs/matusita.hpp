#pragma once
// The Matusita distance between two histogram grids and its derivatives
// (docs/derivation.md [matusita] to [l-rho]), with the square roots regularised as sqrt(p + eps),
// eps = HistogramGridOptions::sqrt_epsilon:
//
//   e_k(i)   = sqrt(p_k(i) + eps) - sqrt(p*_k(i) + eps)     bin residuals
//   rho_k    = sum_i e_k(i)^2                               the paper's feature
//   J_k(i)   = dp_k(i)/dr / (2 sqrt(p_k(i) + eps))          de_k(i)/dr
//   L_rho_k  = sum_i 2 e_k(i) J_k(i)
//            = sum_i (1 - sqrt((p*_k(i) + eps) / (p_k(i) + eps))) dp_k(i)/dr
#include <Eigen/Core>

#include "histvs/histogram_grid.hpp"

namespace histvs {

using RowsX6 = Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>;

// Throws InvalidArgument unless both grids are computed with the same
// window count and bins.
void checkComparable(const HistogramGrid& current, const HistogramGrid& desired);

// rho (windowCount) and, when L is given, L_rho (windowCount x 6) at the
// current image.
void matusita(const HistogramGrid& current, const HistogramGrid& desired, Eigen::VectorXd& rho, RowsX6* L = nullptr);

// The same from raw histograms, for every windowed histogram feature: p and
// p* (windows x bins) and, when J is given, dp (row k * bins + i, six
// columns) at the current image (or wherever the Jacobian is taken).
void binResiduals(const Eigen::MatrixXd& p, const Eigen::MatrixXd& p_star, double eps, Eigen::VectorXd& e,
                  const RowsX6* dp = nullptr, const Eigen::MatrixXd* p_jacobian = nullptr, RowsX6* J = nullptr);

// Bin residuals (windowCount * bins) and, when J is given, their Jacobian,
// taken from `jacobian_from`: the current grid (the true derivative) or the
// desired one (its value at the goal, constant over the run).
void binResiduals(const HistogramGrid& current, const HistogramGrid& desired, Eigen::VectorXd& e, RowsX6* J = nullptr,
                  const HistogramGrid* jacobian_from = nullptr);

}  // namespace histvs
