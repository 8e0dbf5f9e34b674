// On a plane-only scene the ray-cast renderer must reproduce the planar
// renderer: same image to rounding, same depth, same coverage.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/render/planar_renderer.hpp"
#include "histvs_sim/render/texture.hpp"
#include "raycast_test_support.hpp"

namespace histvs::test {
namespace {

struct CrossCheckCase {
  const char* name;
  Pose cMo;
  int supersampling;
};

class PlaneCrossCheck : public ::testing::TestWithParam<CrossCheckCase> {};

TEST_P(PlaneCrossCheck, MatchesPlanarRenderer) {
  const CrossCheckCase& c = GetParam();
  sim::PlanarScene planar{sim::proceduralTexture(640, 480, 1), 0.36, 0.258};
  sim::SceneDescription d;
  d.surfaces.push_back(plane(0.36, 0.258));  // the same procedural texture, seed 1, 640 x 480
  const sim::RaycastScene scene(d);
  const CameraParameters cam{386, 386, 160, 120};

  sim::Rendering ref;
  sim::renderPlanar(planar, c.cMo, cam, 320, 240, {c.supersampling, 17}, ref);
  sim::RaycastRendering out;
  sim::renderRaycast(scene, c.cMo, cam, 320, 240, {c.supersampling, 17, 2}, out);

  cv::Mat diff;
  cv::absdiff(ref.image, out.image, diff);
  EXPECT_LT(cv::mean(diff)[0], 0.5);
  EXPECT_EQ(out.uncovered, ref.uncovered);
  long coverage_mismatch = 0, both = 0;
  double worst = 0;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const float zr = ref.depth.at<float>(v, u), zo = out.depth.at<float>(v, u);
      if ((zr > 0) != (zo > 0)) ++coverage_mismatch;
      if (zr > 0 && zo > 0) {
        ++both;
        worst = std::max(worst, std::abs(double(zo) - zr) / zr);
      }
      EXPECT_EQ(out.object_id.at<int>(v, u), zo > 0 ? 0 : -1);
    }
  EXPECT_EQ(coverage_mismatch, 0);
  EXPECT_GT(both, 1000);
  EXPECT_LT(worst, 1e-6);
}

INSTANTIATE_TEST_SUITE_P(
    Poses, PlaneCrossCheck,
    ::testing::Values(CrossCheckCase{"frontal", translation(0, 0, 0.6), 1},
                      CrossCheckCase{"frontal_partial", translation(0.08, -0.05, 0.3), 1},
                      CrossCheckCase{"oblique", pose(0.02, -0.01, 0.55, 0.3, -0.2, 0.1), 1},
                      CrossCheckCase{"oblique_strong", pose(-0.05, 0.03, 0.7, -0.6, 0.5, 0.3), 1},
                      CrossCheckCase{"grazing", pose(0, 0.02, 0.5, 1.2, 0, 0), 1},
                      CrossCheckCase{"oblique_k2", pose(0.1, 0.05, 0.5, 0.2, 0.6, -0.4), 2},
                      CrossCheckCase{"oblique_k3", pose(0.02, -0.01, 0.55, 0.3, -0.2, 0.1), 3}),
    [](const auto& info) { return std::string(info.param.name); });

TEST(RaycastSupersampling, AveragesSamplesAndKeepsCentreDepth) {
  sim::SceneDescription d;
  d.surfaces.push_back(plane(0.36, 0.258));
  const sim::RaycastScene scene(d);
  const CameraParameters cam{386, 386, 160, 120};
  const Pose cMo = pose(0.01, 0.0, 0.5, 0.2, -0.1, 0.05);
  sim::RaycastRendering r1, r2, r4;
  sim::renderRaycast(scene, cMo, cam, 320, 240, {1, 0, 1}, r1);
  sim::renderRaycast(scene, cMo, cam, 320, 240, {2, 0, 1}, r2);
  sim::renderRaycast(scene, cMo, cam, 320, 240, {4, 0, 1}, r4);
  EXPECT_EQ(r1.rays, 320L * 240);
  EXPECT_EQ(r2.rays, 320L * 240 * 5);  // 4 samples and the centre
  EXPECT_EQ(r4.rays, 320L * 240 * 17);
  // Depth, ids and coverage come from the centre ray whatever k is.
  EXPECT_EQ(cv::norm(r1.depth, r4.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(r1.object_id, r2.object_id, cv::NORM_INF), 0.0);
  EXPECT_EQ(r1.uncovered, r4.uncovered);
  // Averaging keeps the mean brightness and removes high frequencies.
  EXPECT_NEAR(cv::mean(r1.image)[0], cv::mean(r4.image)[0], 1.0);
  cv::Mat d1, d4;
  cv::Laplacian(r1.image, d1, CV_32F);
  cv::Laplacian(r4.image, d4, CV_32F);
  EXPECT_LT(cv::norm(d4), cv::norm(d1));
  EXPECT_GT(cv::norm(r1.image, r2.image, cv::NORM_L1), 0.0);
}

}  // namespace
}  // namespace histvs::test
