#pragma once
// Robust window weights for the histogram features (docs/derivation.md
// [robust-windows]): each window's rows of e and J are multiplied by the
// square root of Tukey's biweight of its Hellinger distance above the
// median, scaled by the median absolute deviation. Private to the library.
#include <vector>

#include "histvs/matusita.hpp"

namespace histvs::detail {

// e and J hold `bins` rows per window; distance and scratch have one entry
// per window (allocated once by the caller).
void weighWindows(Eigen::VectorXd& e, RowsX6& J, int bins, std::vector<double>& distance,
                  std::vector<double>& scratch);

}  // namespace histvs::detail
