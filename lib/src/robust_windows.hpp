#pragma once
// Robust window weights for the histogram features and the ZNCC tiles
// (docs/derivation.md [robust-windows], [robust-tiles]): Tukey's biweight
// of each window's distance above the median, scaled by the median absolute
// deviation. Private to the library.
#include <vector>

#include "histvs/matusita.hpp"

namespace histvs::detail {

// weight[k] = w(r_k) of [robust-windows] for the distances; scratch and
// weight are resized to distance's size (allocated once by a caller that
// keeps them).
void tukeyWeights(const std::vector<double>& distance, std::vector<double>& scratch, std::vector<double>& weight);

// e and J hold `bins` rows per window; distance, scratch and weight have one
// entry per window (allocated once by the caller). Each window's rows are
// multiplied by the square root of its weight.
void weighWindows(Eigen::VectorXd& e, RowsX6& J, int bins, std::vector<double>& distance,
                  std::vector<double>& scratch, std::vector<double>& weight);

}  // namespace histvs::detail
