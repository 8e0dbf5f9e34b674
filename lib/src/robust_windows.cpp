#include "robust_windows.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>

namespace histvs::detail {

namespace {

// A float's bits as an unsigned key in the floats' order (negatives flipped
// whole, positives above them), and back.
std::uint32_t keyOf(float f) {
  std::uint32_t u;
  std::memcpy(&u, &f, sizeof u);
  return (u >> 31) ? ~u : (u | 0x80000000u);
}

float floatOf(std::uint32_t key) {
  const std::uint32_t u = (key >> 31) ? (key & 0x7FFFFFFFu) : ~key;
  float f;
  std::memcpy(&f, &u, sizeof f);
  return f;
}

// The key of rank k among keys[0..n), which it reorders: three digits of
// 11, 11 and 10 bits, the most significant first; each pass counts the
// digit over the candidates and keeps, at the front, those in the bucket
// that holds rank k.
std::uint32_t keyOfRank(std::uint32_t* keys, std::size_t n, std::size_t k) {
  constexpr int kShift[3] = {21, 10, 0};
  constexpr std::uint32_t kMask[3] = {0x7FF, 0x7FF, 0x3FF};
  std::array<std::size_t, 2048> count;
  for (int pass = 0; pass < 3; ++pass) {
    const int shift = kShift[pass];
    const std::uint32_t mask = kMask[pass];
    count.fill(0);
    for (std::size_t i = 0; i < n; ++i) ++count[(keys[i] >> shift) & mask];
    std::uint32_t bucket = 0;
    while (k >= count[bucket]) k -= count[bucket++];
    if (pass == 2) return (keys[0] & ~mask) | bucket;  // the candidates share every other bit
    std::size_t kept = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (((keys[i] >> shift) & mask) == bucket) keys[kept++] = keys[i];
    n = kept;
  }
  return keys[0];  // not reached: the third pass returns
}

}  // namespace

MedianAndMad medianAndMad(const std::vector<float>& values, std::size_t n, std::vector<std::uint32_t>& scratch) {
  scratch.resize(n);
  for (std::size_t i = 0; i < n; ++i) scratch[i] = keyOf(values[i]);
  MedianAndMad m;
  m.median = floatOf(keyOfRank(scratch.data(), n, n / 2));
  // As the template computes it: |value - median| in double, then a float.
  for (std::size_t i = 0; i < n; ++i) scratch[i] = keyOf(static_cast<float>(std::abs(values[i] - m.median)));
  m.mad = floatOf(keyOfRank(scratch.data(), n, n / 2));
  return m;
}

void tukeyWeights(const std::vector<double>& distance, double c, std::vector<double>& scratch,
                  std::vector<double>& weight) {
  const std::size_t n = distance.size();
  weight.resize(n);
  if (n == 0) return;
  const MedianAndMad m = medianAndMad(distance, n, scratch);
  const double med = m.median;
  // 1.4826 MAD estimates a normal spread; the floor keeps windows that are
  // all alike (a clean view) from being cut on noise.
  const double spread = std::max(1.4826 * m.mad, 0.1 * med + 1e-9);
  for (std::size_t k = 0; k < n; ++k) {
    const double r = std::max(0.0, distance[k] - med) / (c * spread);
    weight[k] = r < 1 ? (1 - r * r) * (1 - r * r) : 0.0;
  }
}

void weighWindows(Eigen::VectorXd& e, RowsX6& J, int bins, double c, std::vector<double>& distance,
                  std::vector<double>& scratch, std::vector<double>& weight) {
  for (std::size_t k = 0; k < distance.size(); ++k)
    distance[k] = e.segment(static_cast<Eigen::Index>(k) * bins, bins).norm();
  tukeyWeights(distance, c, scratch, weight);
  for (std::size_t k = 0; k < distance.size(); ++k) {
    const double root = std::sqrt(weight[k]);
    const auto rows = static_cast<Eigen::Index>(k) * bins;
    e.segment(rows, bins) *= root;
    J.middleRows(rows, bins) *= root;
  }
}

}  // namespace histvs::detail
