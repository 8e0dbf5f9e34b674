#include "parse.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <vector>

#include "histvs/error.hpp"
#include "histvs/method_file.hpp"

namespace histvs::cli {

namespace {

std::vector<double> numbers(const std::string& option, const std::string& text, char sep, std::size_t count,
                            const char* shape) {
  std::vector<double> out;
  std::size_t start = 0;
  while (true) {
    const std::size_t end = text.find(sep, start);
    const std::string part = text.substr(start, end == std::string::npos ? std::string::npos : end - start);
    double value = 0;
    const char* first = part.data();
    const char* last = part.data() + part.size();
    while (first < last && *first == ' ') ++first;
    const auto [ptr, ec] = std::from_chars(first, last, value);
    if (part.empty() || ec != std::errc() || ptr != last || !std::isfinite(value))
      detail::fail("Option ", option, " expects ", shape, ", got '", text, "' ('", part, "' is not a finite number).");
    out.push_back(value);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  if (out.size() != count)
    detail::fail("Option ", option, " expects ", shape, " (", count, " values), got '", text, "' (", out.size(),
                 " values).");
  return out;
}

}  // namespace

std::pair<double, double> parseRealPair(const std::string& option, const std::string& text) {
  const auto n = numbers(option, text, ',', 2, "x,y");
  return {n[0], n[1]};
}

Eigen::Vector3d parsePoint(const std::string& option, const std::string& text) {
  const auto n = numbers(option, text, ',', 3, "x,y,z");
  return {n[0], n[1], n[2]};
}

Vector6d parsePose(const std::string& option, const std::string& text) {
  const auto n = numbers(option, text, ',', 6, "tx,ty,tz,rx,ry,rz (metres, degrees)");
  // Bounds that keep every pose, distance and angle computed from it finite
  // (a 1e300 m offset makes its error's norm infinite): no camera looks at a
  // scene from a kilometre, and a rotation beyond a full turn is a smaller one.
  const double t = std::hypot(n[0], n[1], n[2]), angle = std::hypot(n[3], n[4], n[5]);
  if (!(t <= kMaxPoseTranslation_m && angle <= kMaxPoseRotation_deg))
    detail::fail("Option ", option, " expects tx,ty,tz,rx,ry,rz (metres, degrees) with a translation of at most ",
                 kMaxPoseTranslation_m, " m and a rotation of at most ", kMaxPoseRotation_deg, " deg, got '", text,
                 "' (", t, " m, ", angle, " deg).");
  Vector6d r;
  for (int i = 0; i < 3; ++i) r(i) = n[i];
  for (int i = 3; i < 6; ++i) r(i) = n[i] * M_PI / 180.0;
  return r;
}

std::pair<int, int> parseIntSize(const std::string& option, const std::string& text) {
  const auto n = numbers(option, text, 'x', 2, "WxH");
  for (double v : n)
    if (v != std::floor(v) || v < 1 || v > 100000)
      detail::fail("Option ", option, " expects two positive integers WxH, got '", text, "'.");
  return {static_cast<int>(n[0]), static_cast<int>(n[1])};
}

std::pair<int, int> parseImageSize(const std::string& option, const std::string& text) {
  const auto [w, h] = parseIntSize(option, text);
  const long long pixels = static_cast<long long>(w) * h;
  if (pixels > kMaxImagePixels)
    detail::fail("Option ", option, " asks for ", w, " x ", h, " = ", pixels, " pixels; at most ", kMaxImagePixels,
                 " (8192 x 4096) are allowed, each needing tens of bytes in the renderer and the features.");
  return {w, h};
}

std::pair<double, double> parseRealSize(const std::string& option, const std::string& text) {
  const auto n = numbers(option, text, 'x', 2, "WxH");
  for (double v : n)
    if (!(v > 0)) detail::fail("Option ", option, " expects two positive sizes WxH, got '", text, "'.");
  return {n[0], n[1]};
}

CameraParameters parseCamera(const std::string& option, const std::string& text) {
  const auto n = numbers(option, text, ',', 4, "px,py,u0,v0");
  CameraParameters c{n[0], n[1], n[2], n[3]};
  c.validate();
  return c;
}

Vector6d parseBounds(const std::string& option, const std::string& text, const char* units) {
  if (text == "visp") {
    Vector6d b;
    b << 0.2, 0.2, 0.2, 0.7, 0.7, 0.7;
    return b;
  }
  const std::string shape = std::string("T,R or six values (") + units + ")";
  const std::size_t commas = static_cast<std::size_t>(std::count(text.begin(), text.end(), ','));
  const auto n = numbers(option, text, ',', commas == 5 ? 6 : 2, shape.c_str());
  Vector6d b;
  if (n.size() == 6)
    for (int i = 0; i < 6; ++i) b(i) = n[static_cast<std::size_t>(i)];
  else
    b << n[0], n[0], n[0], n[1], n[1], n[1];
  for (int i = 0; i < 6; ++i)
    if (!(b(i) > 0)) detail::fail("Option ", option, " expects positive bounds, got '", text, "'.");
  return b;
}

std::string join(const std::vector<std::string>& items, const char* separator) {
  std::string out;
  for (const std::string& i : items) {
    if (!out.empty()) out += separator;
    out += i;
  }
  return out;
}

const char* const kSetHelp =
    "Any option of the method, by its place in the --dry-run's \"method\": PLACE=VALUE, e.g. stages.1.bins=12, "
    "stages.2.tiles=[6,4], stages.*.robust=true (every stage that has it), control.lambda=9 (stages counted from 1; "
    "the value is JSON, a bare word a word); applied after the options above, in order; repeatable (docs/usage.md)";

Method withOptions(const std::string& option, Method m, const std::vector<std::string>& assignments) {
  for (const std::string& a : assignments) {
    const std::size_t eq = a.find('=');
    if (eq == std::string::npos || eq == 0)
      detail::fail(option, " takes PLACE=VALUE (e.g. stages.1.bins=12), got '", a, "'.");
    try {
      m = withOption(m, a.substr(0, eq), a.substr(eq + 1));
    } catch (const InvalidArgument& e) {
      detail::fail(option, " ", a, ": ", e.what());
    }
  }
  return m;
}

}  // namespace histvs::cli
