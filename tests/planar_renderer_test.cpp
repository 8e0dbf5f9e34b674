#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "histvs/error.hpp"
#include "histvs_sim/planar_renderer.hpp"
#include "histvs_sim/texture.hpp"

using namespace histvs;
using namespace histvs::sim;

namespace {

PlanarScene uniformScene(int level, double w = 2.0, double h = 2.0) {
  PlanarScene s;
  s.texture = cv::Mat(64, 64, CV_8UC1, cv::Scalar(level));
  s.width_m = w;
  s.height_m = h;
  return s;
}

Pose cameraAt(double tx, double ty, double tz, double rx, double ry, double rz) {
  Vector6d r;
  r << tx, ty, tz, rx, ry, rz;
  return poseFromVector(r);
}

const CameraParameters kCam{386, 386, 160, 120};

}  // namespace

TEST(PlanarRenderer, DrawsEveryPixelIncludingTheLastRowAndColumn) {
  Rendering r;
  renderPlanar(uniformScene(200), cameraAt(0, 0, 0.5, 0, 0, 0), kCam, 320, 240, {}, r);
  EXPECT_EQ(r.uncovered, 0);
  EXPECT_EQ(cv::countNonZero(r.image != 200), 0);
  EXPECT_EQ(r.image.at<std::uint8_t>(239, 319), 200);
  EXPECT_EQ(r.image.at<std::uint8_t>(239, 0), 200);
  EXPECT_EQ(r.image.at<std::uint8_t>(0, 319), 200);
}

TEST(PlanarRenderer, DepthIsExactOnAnObliquePlane) {
  const Pose cMo = cameraAt(0.05, -0.02, 0.7, 0.3, -0.2, 0.1);
  Rendering r;
  renderPlanar(uniformScene(90, 4, 4), cMo, kCam, 320, 240, {}, r);
  const Eigen::Vector3d n = cMo.linear().col(2);
  const double no = n.dot(cMo.translation());
  for (int v = 0; v < 240; v += 17)
    for (int u = 0; u < 320; u += 13) {
      const Eigen::Vector3d d((u - 160.0) / 386, (v - 120.0) / 386, 1);
      EXPECT_NEAR(r.depth.at<float>(v, u), no / n.dot(d), 1e-6 * no / n.dot(d));
    }
}

TEST(PlanarRenderer, EdgeOnAndBehindTheCameraGiveAnEmptyViewNotACrash) {
  Rendering r;
  RenderOptions o;
  o.background = 17;
  // Plane containing the optical centre, seen edge-on (rotated 90 deg about y).
  renderPlanar(uniformScene(200), cameraAt(0, 0, 0, 0, M_PI / 2, 0), kCam, 320, 240, o, r);
  EXPECT_GE(r.uncovered, 320 * 239);
  EXPECT_EQ(cv::countNonZero(r.depth > 0), 320 * 240 - r.uncovered);
  // Plane behind the camera.
  renderPlanar(uniformScene(200), cameraAt(0, 0, -1, 0, 0, 0), kCam, 320, 240, o, r);
  EXPECT_EQ(r.uncovered, 320 * 240);
  EXPECT_EQ(cv::countNonZero(r.image != 17), 0);
  EXPECT_EQ(cv::countNonZero(r.depth != 0), 0);
}

TEST(PlanarRenderer, SupersamplingAveragesAcrossTheRectangleEdge) {
  // A plane ending exactly in the middle of a pixel column: with 4 x 4
  // samples that column is half texture, half background.
  PlanarScene s = uniformScene(200, 1.0, 4.0);
  RenderOptions o;
  o.supersampling = 4;
  o.background = 0;
  Rendering r;
  // At Z = 1 the plane's right edge, at camera x = tx + 0.5, falls on pixel
  // u = 160 + 386 (tx + 0.5): tx = 40 / 386 - 0.5 puts it through the centre of column 200.
  renderPlanar(s, cameraAt(40.0 / 386 - 0.5, 0, 1, 0, 0, 0), kCam, 320, 240, o, r);
  EXPECT_NEAR(r.image.at<std::uint8_t>(120, 200), 100, 1);
  EXPECT_EQ(r.image.at<std::uint8_t>(120, 198), 200);
  EXPECT_EQ(r.image.at<std::uint8_t>(120, 202), 0);
}

TEST(PlanarRenderer, BadInputIsRejectedWithASentence) {
  Rendering r;
  PlanarScene empty;
  EXPECT_THROW(renderPlanar(empty, cameraAt(0, 0, 1, 0, 0, 0), kCam, 320, 240, {}, r), InvalidArgument);
  RenderOptions o;
  o.supersampling = 0;
  EXPECT_THROW(renderPlanar(uniformScene(1), cameraAt(0, 0, 1, 0, 0, 0), kCam, 320, 240, o, r), InvalidArgument);
  EXPECT_THROW(renderPlanar(uniformScene(1), cameraAt(0, 0, 1, 0, 0, 0), {0, 386, 160, 120}, 320, 240, {}, r),
               InvalidArgument);
  Pose nan = cameraAt(0, 0, 1, 0, 0, 0);
  nan.translation().x() = std::nan("");
  EXPECT_THROW(renderPlanar(uniformScene(1), nan, kCam, 320, 240, {}, r), InvalidArgument);
}

TEST(Texture, ProceduralIsDeterministicAndKlimtLoadsWhenInstalled) {
  const cv::Mat a = proceduralTexture(64, 48, 3), b = proceduralTexture(64, 48, 3);
  EXPECT_EQ(cv::countNonZero(a != b), 0);
  double lo, hi;
  cv::minMaxLoc(a, &lo, &hi);
  EXPECT_LT(lo, 20);
  EXPECT_GT(hi, 235);
  if (!defaultTexturePath().empty()) {
    const cv::Mat k = loadTexture(defaultTexturePath());
    EXPECT_EQ(k.type(), CV_8UC1);
    EXPECT_GT(k.cols, 100);
  }
}
