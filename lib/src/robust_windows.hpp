#pragma once
// Robust weights for the histogram features, the ZNCC tiles and pixels and
// the photometric pixels (docs/derivation.md section 8): Tukey's biweight,
// scaled by the median absolute deviation. Private to the library.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "histvs/matusita.hpp"
#include "rank_median.hpp"

namespace histvs::detail {

struct MedianAndMad {
  double median = 0, mad = 0;
};

// The median of values[0..n) and the median of |values - median|, each the
// element of rank n / 2 (0-based), through `scratch` (resized to n). n > 0.
template <class Values, class T>
MedianAndMad medianAndMad(const Values& values, std::size_t n, std::vector<T>& scratch) {
  auto rank = [&] { return static_cast<double>(rankMedian(scratch)); };
  scratch.resize(n);
  for (std::size_t i = 0; i < n; ++i) scratch[i] = static_cast<T>(values[i]);
  MedianAndMad m;
  m.median = rank();
  for (std::size_t i = 0; i < n; ++i) scratch[i] = static_cast<T>(std::abs(values[i] - m.median));
  m.mad = rank();
  return m;
}

// The same for floats, exactly (the same two elements), by a radix select
// over their bit patterns in place of nth_element: two passes over the n
// values and a few over the candidates that share the sought element's
// leading bits. What the ZNCC pixel mask sorts is one float per pixel, and
// nth_element on them cost more than both of its passes together.
MedianAndMad medianAndMad(const std::vector<float>& values, std::size_t n, std::vector<std::uint32_t>& scratch);

// weight[k] = w(r_k) of [robust-windows] for the distances, with Tukey's
// constant c; scratch and weight are resized to distance's size (allocated
// once by a caller that keeps them).
void tukeyWeights(const std::vector<double>& distance, double c, std::vector<double>& scratch,
                  std::vector<double>& weight);

// e and J hold `bins` rows per window; distance, scratch and weight have one
// entry per window (allocated once by the caller). Each window's rows are
// multiplied by the square root of its weight (tukeyWeights with c).
void weighWindows(Eigen::VectorXd& e, RowsX6& J, int bins, double c, std::vector<double>& distance,
                  std::vector<double>& scratch, std::vector<double>& weight);

}  // namespace histvs::detail
