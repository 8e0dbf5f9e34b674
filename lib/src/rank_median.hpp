#pragma once
// The median the library uses everywhere: the element of rank n / 2
// (0-based) of n > 0 values, the upper of the two middle ones for an even n.
// Private to the library.
#include <algorithm>
#include <cstddef>
#include <vector>

namespace histvs::detail {

// Reorders v (nth_element) and returns its element of rank v.size() / 2.
template <class T>
T rankMedian(std::vector<T>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace histvs::detail
