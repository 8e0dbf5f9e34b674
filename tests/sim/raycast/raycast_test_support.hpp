#pragma once
// Helpers shared by the ray-cast renderer's tests.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_description.hpp"

namespace histvs::test {

inline Pose pose(double tx, double ty, double tz, double rx, double ry, double rz) {
  Vector6d r;
  r << tx, ty, tz, rx, ry, rz;
  return poseFromVector(r);
}

inline Pose translation(double x, double y, double z) { return pose(x, y, z, 0, 0, 0); }

// The camera-frame direction of pixel (u, v), the renderers' convention.
inline Eigen::Vector3d pixelRay(const CameraParameters& c, double u, double v) {
  return {(u - c.u0) / c.px, (v - c.v0) / c.py, 1.0};
}

inline sim::Surface plane(double w, double h, const sim::TextureSpec& texture = {}) {
  sim::Surface s;
  s.kind = sim::SurfaceKind::plane;
  s.width_m = w;
  s.height_m = h;
  s.texture = texture;
  return s;
}

// A directory of its own per test process, removed at exit.
class TempDir {
 public:
  TempDir()
      : path_(std::filesystem::temp_directory_path() /
              ("histvs_raycast_" + std::to_string(::getpid()) + "_" +
               ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string write(const std::string& name, const std::string& text) const {
    const auto p = path_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p.string();
  }
  std::string path(const std::string& name) const { return (path_ / name).string(); }

 private:
  std::filesystem::path path_;
};

}  // namespace histvs::test
