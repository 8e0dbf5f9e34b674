// Minimal consumer of the installed histvs library (CMake package and pkg-config).
#include <histvs/histogram_grid.hpp>
#include <histvs/pose.hpp>

#include <iostream>

int main() {
  histvs::Vector6d xi;
  xi << 0.1, 0.0, 0.0, 0.0, 0.0, 0.2;  // (v, w): translation along x, rotation about z
  const histvs::Pose M = histvs::expSE3(xi);
  std::cout << "expSE3 translation: " << M.translation().transpose() << "\n";

  histvs::HistogramGridOptions opts;
  opts.validate();
  std::cout << "histvs consumer OK\n";
  return 0;
}
