// The library's sentences in Python's terms (module.cpp's exception
// translator): its functions by their Python names (set_desired, not
// setDesired), and pixels as a NumPy user indexes them, [row, column], where
// the library names them (u, v).
#include <regex>

#include "bindings.hpp"

namespace histvs::python {

std::string pythonSentence(const std::string& message) {
  static const std::pair<const char*, const char*> kNames[] = {
      {"Servo::setDesired", "Servo.set_desired"}, {"setDesired", "set_desired"}, {"runServo", "run_servo"},
      {"Frame::colour", "the colour argument"}};
  std::string s = message;
  for (const auto& [cpp, py] : kNames)
    for (std::size_t at = s.find(cpp); at != std::string::npos; at = s.find(cpp, at + std::string(py).size()))
      s.replace(at, std::string(cpp).size(), py);
  static const std::regex kPixel(R"(pixel \((-?\d+), (-?\d+)\))");
  return std::regex_replace(s, kPixel, "[$2, $1] (row $2, column $1)");
}

}  // namespace histvs::python
