#include "histvs_sim/studies/draws.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <random>

namespace histvs::sim {

namespace {

constexpr double kDeg = M_PI / 180.0;

// Uniform double in [0, 1) from 53 random bits: the same on every platform,
// unlike std::uniform_real_distribution.
double uniform(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

double uniform(std::mt19937_64& g, double lo, double hi) { return lo + (hi - lo) * uniform(g); }

Eigen::Vector3d unitVector(std::mt19937_64& g) {
  const double z = 2 * uniform(g) - 1, phi = 2 * M_PI * uniform(g), r = std::sqrt(std::max(0.0, 1 - z * z));
  return {r * std::cos(phi), r * std::sin(phi), z};
}

// `salt` keeps the look-at draws' streams apart from the ball draws' of the
// same seed and index.
std::mt19937_64 drawGenerator(unsigned long long seed, int index, unsigned long long salt) {
  return std::mt19937_64(seed * 0x9E3779B97F4A7C15ull + static_cast<unsigned long long>(index) * 0xBF58476D1CE4E5B9ull +
                         1 + salt);
}

}  // namespace

Vector6d drawOffset(unsigned long long seed, int index, double max_t, double max_r_deg) {
  std::mt19937_64 g = drawGenerator(seed, index, 0);
  const Eigen::Vector3d t = unitVector(g) * (max_t * std::cbrt(uniform(g)));
  const Eigen::Vector3d r = unitVector(g) * (max_r_deg * kDeg * uniform(g));
  Vector6d out;
  out << t, r;
  return out;
}

LookAtDraw drawLookAt(unsigned long long seed, int index, double d, double scale, double max_roll_deg) {
  std::mt19937_64 g = drawGenerator(seed, index, 0x94D049BB133111EBull);
  const double s = scale * d;
  LookAtDraw out;
  out.position_m = Eigen::Vector3d(uniform(g, -s, s), uniform(g, -s, s), -d + uniform(g, -s / 4, s / 4));
  const double radius = uniform(g, 0.13 * s, 0.53 * s), phi = uniform(g, 0, 2 * M_PI);
  out.look_at_m = Eigen::Vector2d(radius * std::cos(phi), radius * std::sin(phi));
  out.roll_deg = uniform(g, -max_roll_deg, max_roll_deg);
  return out;
}

Vector6d lookAtOffset(const LookAtDraw& draw, double d) {
  const Eigen::Vector3d target(draw.look_at_m.x(), draw.look_at_m.y(), 0);
  const Eigen::Vector3d axis = (target - draw.position_m).normalized();
  // oRc: the desired camera's axes (the scene's, o R c* = I) turned onto the
  // look-at direction, then rolled about the new optical axis.
  const Eigen::Matrix3d turn = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  const Eigen::Matrix3d oRc = turn * Eigen::AngleAxisd(draw.roll_deg * kDeg, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Pose oMc = Pose::Identity();
  oMc.linear() = oRc;
  oMc.translation() = draw.position_m;
  Pose cdMo = Pose::Identity();
  cdMo.translation() = Eigen::Vector3d(0, 0, d);
  return vectorFromPose(cdMo * oMc);
}

}  // namespace histvs::sim
