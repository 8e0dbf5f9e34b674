// Minimal consumer of the installed histvs library (CMake package and
// pkg-config), in C++17: the servo object on two synthetic frames.
#include <histvs/report.hpp>
#include <histvs/servo.hpp>

#include <cmath>
#include <cstdint>
#include <iostream>
#include <vector>

int main() {
  // A smooth texture and the same texture shifted by a pixel.
  const int w = 320, h = 240;
  std::vector<std::uint8_t> desired(static_cast<std::size_t>(w) * h), current(desired.size());
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      auto g = [&](double x) { return static_cast<std::uint8_t>(127 + 100 * std::sin(x / 9.0) * std::cos(v / 7.0)); };
      desired[static_cast<std::size_t>(v) * w + u] = g(u);
      current[static_cast<std::size_t>(v) * w + u] = g(u + 1);
    }
  histvs::Servo servo(histvs::method(histvs::kDefaultMethod), {386, 386, 160, 120}, w, h);
  servo.setDesired({histvs::GreyView(desired.data(), w, h), {}, 0.8});
  const histvs::ServoStep step = servo.step({histvs::GreyView(current.data(), w, h), {}, 0.8});
  std::cout << "status " << histvs::toString(step.status) << ", stage " << step.stage << ", velocity "
            << step.velocity.transpose() << "\n";
  if (!step.velocity.allFinite() || step.velocity.isZero()) return 1;
  std::cout << histvs::toJson(servo)["method"]["name"] << "\nhistvs consumer OK\n";
  return 0;
}
