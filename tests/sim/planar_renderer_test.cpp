#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "histvs/error.hpp"
#include "histvs_sim/render/planar_renderer.hpp"
#include "histvs_sim/render/texture.hpp"
#include "lib/planar_view.hpp"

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

namespace {

// The renderer's definition, pixel by pixel and sample by sample: intersect
// the ray with the plane, map the hit to texel coordinates (centres at
// integers), sample bilinearly with clamping, average k x k samples with the
// background standing in for samples that miss, and round to 8 bits.
struct Reference {
  cv::Mat image;  // CV_8UC1
  cv::Mat depth;  // CV_64FC1
  long uncovered = 0;
};

Reference referenceRendering(const PlanarScene& s, const Pose& cMo, const CameraParameters& cam, int width, int height,
                             int k, int background) {
  const Eigen::Matrix3d R = cMo.linear();
  const Eigen::Vector3d o = cMo.translation(), n = R.col(2);
  auto trace = [&](double u, double v, double& grey) {
    const Eigen::Vector3d d((u - cam.u0) / cam.px, (v - cam.v0) / cam.py, 1.0);
    if (std::abs(n.dot(d)) < 1e-12) return 0.0;
    const double z = n.dot(o) / n.dot(d);
    if (!(z > 0)) return 0.0;
    const Eigen::Vector3d X = R.transpose() * (z * d - o);
    if (std::abs(X.x()) > s.width_m / 2 || std::abs(X.y()) > s.height_m / 2) return 0.0;
    const double tu = std::clamp((X.x() / s.width_m + 0.5) * s.texture.cols - 0.5, 0.0, s.texture.cols - 1.0);
    const double tv = std::clamp((X.y() / s.height_m + 0.5) * s.texture.rows - 0.5, 0.0, s.texture.rows - 1.0);
    const int u0 = std::min(static_cast<int>(tu), s.texture.cols - 2), v0 = std::min(static_cast<int>(tv), s.texture.rows - 2);
    const double a = tu - u0, b = tv - v0;
    auto t = [&](int r, int c) { return double(s.texture.at<std::uint8_t>(r, c)); };
    grey = (1 - b) * ((1 - a) * t(v0, u0) + a * t(v0, u0 + 1)) + b * ((1 - a) * t(v0 + 1, u0) + a * t(v0 + 1, u0 + 1));
    return z;
  };
  Reference r;
  r.image.create(height, width, CV_8UC1);
  r.depth.create(height, width, CV_64FC1);
  for (int v = 0; v < height; ++v)
    for (int u = 0; u < width; ++u) {
      double grey = 0;
      r.depth.at<double>(v, u) = trace(u, v, grey);
      if (r.depth.at<double>(v, u) == 0) ++r.uncovered;
      double acc = 0;
      for (int j = 0; j < k; ++j)
        for (int i = 0; i < k; ++i)
          acc += trace(u + (i + 0.5) / k - 0.5, v + (j + 0.5) / k - 0.5, grey) > 0 ? grey : background;
      r.image.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(std::lround(std::clamp(acc / (k * k), 0.0, 255.0)));
    }
  return r;
}

}  // namespace

TEST(PlanarRenderer, MatchesAPerPixelRayPlaneReferenceAtObliquePoses) {
  PlanarScene s;
  s.texture = proceduralTexture(97, 71, 5);
  s.width_m = 0.36;
  s.height_m = 0.26;
  // Oblique views, each showing some of the rectangle's edges, seen from
  // either side of the plane.
  const Pose poses[] = {cameraAt(0.03, -0.02, 0.45, 0.5, -0.4, 0.3), cameraAt(-0.12, 0.05, 0.6, -0.7, 0.2, -1.1),
                        cameraAt(0.1, 0.08, 0.35, 0.2, 0.9, 2.5), cameraAt(0.02, 0.01, 0.5, M_PI - 0.4, 0.3, 0.2)};
  for (const Pose& cMo : poses)
    for (int k : {1, 3}) {
      SCOPED_TRACE("supersampling " + std::to_string(k));
      RenderOptions o;
      o.supersampling = k;
      o.background = 31;
      Rendering r;
      renderPlanar(s, cMo, kCam, 320, 240, o, r);
      const Reference ref = referenceRendering(s, cMo, kCam, 320, 240, k, o.background);
      EXPECT_EQ(r.uncovered, ref.uncovered);
      EXPECT_GT(ref.uncovered, 0);
      EXPECT_LT(ref.uncovered, 320 * 240);
      double max_diff = 0, sum_diff = 0;
      for (int v = 0; v < 240; ++v)
        for (int u = 0; u < 320; ++u) {
          const double diff = std::abs(r.image.at<std::uint8_t>(v, u) - ref.image.at<std::uint8_t>(v, u));
          max_diff = std::max(max_diff, diff);
          sum_diff += diff;
          const double z = ref.depth.at<double>(v, u);
          ASSERT_NEAR(r.depth.at<float>(v, u), z, 1e-6 * z) << "at (" << u << ", " << v << ")";
        }
      // Only the rounding of averages within float error of a half may differ.
      EXPECT_LE(max_diff, 1.0);
      EXPECT_LT(sum_diff / (320 * 240), 0.05);
    }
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

// The library's suites draw their views without the simulator
// (tests/lib/planar_view.hpp); they are the simulator's views: the same
// texture, and the same grey levels but for rounding (the renderer's vector
// paths fuse multiply-adds) on a few pixels, by one level at most.
TEST(PlanarRenderer, TheLibrarySuitesViewsAreTheSimulatorsViews) {
  const test::Image lib_procedural = test::proceduralTexture(640, 480, 7);
  const cv::Mat sim_procedural = proceduralTexture(640, 480, 7);
  int texture_off = 0;
  for (int v = 0; v < 480; ++v)
    for (int u = 0; u < 640; ++u) {
      const int d = std::abs(lib_procedural.at(v, u) - sim_procedural.at<std::uint8_t>(v, u));
      EXPECT_LE(d, 1) << u << ", " << v;
      texture_off += d > 0;
    }
  EXPECT_LT(texture_off, 640 * 480 / 100);
  for (test::Texture t : {test::Texture::klimt, test::Texture::procedural}) {
    test::View view = test::paperView(t);
    PlanarScene scene;
    scene.texture = cv::Mat(view.scene.texture.rows, view.scene.texture.cols, CV_8UC1,
                            view.scene.texture.pixels.data()).clone();
    scene.width_m = view.scene.width_m;
    scene.height_m = view.scene.height_m;
    Vector6d off;
    off << 0.04, -0.03, 0.1, 0.1, -0.15, 0.4;
    for (double k : {0.0, 0.3, 1.0, 4.0}) {
      const Pose cdMc = poseFromVector(k * off);
      test::DepthImage depth;
      const test::Image lib = view.image(cdMc, &depth);
      Rendering r;
      renderPlanar(scene, view.cMo(cdMc), view.camera, view.width, view.height, {}, r);
      int off_by_one = 0;
      for (int v = 0; v < view.height; ++v)
        for (int u = 0; u < view.width; ++u) {
          const int d = std::abs(lib.at(v, u) - r.image.at<std::uint8_t>(v, u));
          ASSERT_LE(d, 1) << test::name(t) << " scale " << k << " pixel " << u << ", " << v;
          off_by_one += d;
          EXPECT_NEAR(depth.at(v, u), r.depth.at<float>(v, u), 1e-5 * (1 + depth.at(v, u)));
        }
      EXPECT_LT(off_by_one, view.width * view.height / 1000) << test::name(t) << " scale " << k;
    }
  }
}
