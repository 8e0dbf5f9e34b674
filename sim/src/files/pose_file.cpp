#include "histvs_sim/files/pose_file.hpp"

#include <Eigen/SVD>
#include <cmath>
#include <fstream>
#include <sstream>

#include "histvs/error.hpp"

namespace histvs::sim {

namespace {

std::vector<double> numbersOf(const std::string& text, const std::string& where) {
  std::istringstream in(text);
  std::vector<double> out;
  std::string word;
  while (in >> word) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(word, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != word.size() || !std::isfinite(x))
      detail::fail(where, " holds '", word, "', which is not a finite number.");
    out.push_back(x);
  }
  return out;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path);
  if (!in) detail::fail("Pose file '", path, "' cannot be opened.");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

}  // namespace

Pose poseFromNumbers(const std::vector<double>& n, const std::string& where) {
  Pose M = Pose::Identity();
  if (n.size() == 6) {
    Vector6d r;
    for (int i = 0; i < 6; ++i) r(i) = n[static_cast<std::size_t>(i)];
    return poseFromVector(r);
  }
  if (n.size() != 16 && n.size() != 12)
    detail::fail(where, " holds ", n.size(),
                 " numbers; a pose is 16 (a 4 x 4 matrix, row by row), 12 (its first three rows) or 6 (tx ty tz "
                 "and theta-u).");
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = n[static_cast<std::size_t>(4 * r + c)];
    M.translation()(r) = n[static_cast<std::size_t>(4 * r + 3)];
  }
  if (n.size() == 16 && !(std::abs(n[12]) < 1e-9 && std::abs(n[13]) < 1e-9 && std::abs(n[14]) < 1e-9 &&
                          std::abs(n[15] - 1) < 1e-9))
    detail::fail(where, ": a pose's last row must be 0 0 0 1, got ", n[12], " ", n[13], " ", n[14], " ", n[15], ".");
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (!(off < 1e-4) || R.determinant() < 0)
    detail::fail(where, ": the rotation must be orthonormal with determinant 1, got R^T R off the identity by ", off,
                 ".");
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  M.linear() = svd.matrixU() * svd.matrixV().transpose();
  return M;
}

Pose loadPoseFile(const std::string& path) {
  const std::string where = "Pose file '" + path + "'";
  return poseFromNumbers(numbersOf(readAll(path), where), where);
}

std::vector<Pose> loadPoseList(const std::string& path) {
  std::istringstream in(readAll(path));
  std::vector<Pose> out;
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    const std::size_t start = line.find_first_not_of(" \t\r");
    if (start == std::string::npos || line[start] == '#') continue;
    const std::string where = "Pose file '" + path + "' line " + std::to_string(number);
    out.push_back(poseFromNumbers(numbersOf(line, where), where));
  }
  if (out.empty()) detail::fail("Pose file '", path, "' holds no pose.");
  return out;
}

}  // namespace histvs::sim
