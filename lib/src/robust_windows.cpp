#include "robust_windows.hpp"

#include <algorithm>
#include <cmath>

namespace histvs::detail {

void tukeyWeights(const std::vector<double>& distance, std::vector<double>& scratch, std::vector<double>& weight) {
  const std::size_t n = distance.size();
  weight.resize(n);
  if (n == 0) return;
  const MedianAndMad m = medianAndMad(distance, n, scratch);
  const double med = m.median;
  // 1.4826 MAD estimates a normal spread; the floor keeps windows that are
  // all alike (a clean view) from being cut on noise.
  const double spread = std::max(1.4826 * m.mad, 0.1 * med + 1e-9);
  constexpr double kTukey = 4.685;
  for (std::size_t k = 0; k < n; ++k) {
    const double r = std::max(0.0, distance[k] - med) / (kTukey * spread);
    weight[k] = r < 1 ? (1 - r * r) * (1 - r * r) : 0.0;
  }
}

void weighWindows(Eigen::VectorXd& e, RowsX6& J, int bins, std::vector<double>& distance,
                  std::vector<double>& scratch, std::vector<double>& weight) {
  for (std::size_t k = 0; k < distance.size(); ++k)
    distance[k] = e.segment(static_cast<Eigen::Index>(k) * bins, bins).norm();
  tukeyWeights(distance, scratch, weight);
  for (std::size_t k = 0; k < distance.size(); ++k) {
    const double root = std::sqrt(weight[k]);
    const auto rows = static_cast<Eigen::Index>(k) * bins;
    e.segment(rows, bins) *= root;
    J.middleRows(rows, bins) *= root;
  }
}

}  // namespace histvs::detail
