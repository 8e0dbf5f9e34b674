// histvs render: one ray-cast view of a YAML scene with its exact depth,
// for people (image and colour-mapped depth) and for programs (16-bit
// millimetre PNG, float PFM, object ids).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <opencv2/imgproc.hpp>

#include "commands.hpp"
#include "histvs/error.hpp"
#include "histvs_sim/files/atomic_file.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/studies/output_folder.hpp"
#include "parse.hpp"

namespace histvs::cli {

namespace {

struct RenderArgs {
  std::string scene;
  std::string pose = "0,0,0.8,0,0,0";
  std::string out = "out/render";
  std::string camera = "386,386,160,120";
  std::string image_size = "320x240";
  int supersampling = 1, background = 0, threads = 0;
};

// Portable float map: a text header, then rows bottom to top, little-endian
// (the negative scale says so).
std::string pfm(const cv::Mat& depth) {
  std::string s = "Pf\n" + std::to_string(depth.cols) + " " + std::to_string(depth.rows) + "\n-1.0\n";
  const std::size_t row = static_cast<std::size_t>(depth.cols) * sizeof(float);
  const std::size_t header = s.size();
  s.resize(header + row * static_cast<std::size_t>(depth.rows));
  for (int v = 0; v < depth.rows; ++v)
    std::memcpy(&s[header + row * static_cast<std::size_t>(depth.rows - 1 - v)], depth.ptr<float>(v), row);
  return s;
}

// Depth in millimetres, 0 where nothing is hit; values beyond 65.535 m
// saturate and are counted.
cv::Mat depthMillimetres(const cv::Mat& depth, long& saturated) {
  cv::Mat mm(depth.size(), CV_16UC1);
  saturated = 0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const double z = std::round(depth.at<float>(v, u) * 1000.0);
      if (z > 65535) ++saturated;
      mm.at<std::uint16_t>(v, u) = static_cast<std::uint16_t>(std::clamp(z, 0.0, 65535.0));
    }
  return mm;
}

// Near is warm, far is cool, between the nearest and farthest hit; black
// where nothing is hit.
cv::Mat depthColour(const cv::Mat& depth, double& near, double& far) {
  const cv::Mat hit = depth > 0;
  near = 0;
  far = 0;
  if (cv::countNonZero(hit) > 0) cv::minMaxLoc(depth, &near, &far, nullptr, nullptr, hit);
  cv::Mat grey(depth.size(), CV_8UC1, cv::Scalar(0));
  const double span = far > near ? far - near : 1.0;
  for (int v = 0; v < depth.rows; ++v)
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      if (z > 0) grey.at<std::uint8_t>(v, u) = static_cast<std::uint8_t>(std::lround(255.0 * (far - z) / span));
    }
  cv::Mat colour;
  cv::applyColorMap(grey, colour, cv::COLORMAP_TURBO);
  colour.setTo(cv::Scalar(0, 0, 0), ~hit);
  return colour;
}

int runRender(const RenderArgs& a) {
  if (a.scene.empty()) detail::fail("Option --scene is required: a YAML scene file (docs/scene-format.md).");
  const Vector6d p = parsePose("--pose", a.pose);
  const CameraParameters camera = parseCamera("--camera", a.camera);
  const auto [width, height] = parseImageSize("--image-size", a.image_size);
  sim::RaycastOptions options;
  options.supersampling = a.supersampling;
  options.background = a.background;
  options.threads = a.threads;
  options.validate();
  camera.validate();
  sim::createOutputFolder("--out", a.out);

  const auto t0 = std::chrono::steady_clock::now();
  const sim::RaycastScene scene(sim::loadSceneFile(a.scene), a.threads);
  const auto t1 = std::chrono::steady_clock::now();
  sim::RaycastRendering r;
  sim::renderRaycast(scene, poseFromVector(p), camera, width, height, options, r);
  const auto t2 = std::chrono::steady_clock::now();

  const auto path = [&](const char* f) { return (std::filesystem::path(a.out) / f).string(); };
  long saturated = 0;
  double near = 0, far = 0;
  sim::writeImageAtomic(path("image.png"), r.image);
  sim::writeImageAtomic(path("depth_mm.png"), depthMillimetres(r.depth, saturated));
  sim::writeFileAtomic(path("depth.pfm"), pfm(r.depth));
  sim::writeImageAtomic(path("depth_colour.png"), depthColour(r.depth, near, far));
  cv::Mat ids;
  r.object_id.convertTo(ids, CV_16UC1, 1.0, 1.0);  // 0: nothing hit, id + 1 elsewhere
  sim::writeImageAtomic(path("object_id.png"), ids);
  const double build_ms = std::chrono::duration<double, std::milli>(t1 - t0).count();
  const double render_ms = std::chrono::duration<double, std::milli>(t2 - t1).count();
  const nlohmann::json j = {{"scene", a.scene},
                            {"cMo", {p(0), p(1), p(2), p(3) * 180 / M_PI, p(4) * 180 / M_PI, p(5) * 180 / M_PI}},
                            {"camera", {{"px", camera.px}, {"py", camera.py}, {"u0", camera.u0}, {"v0", camera.v0}}},
                            {"image_size", {width, height}},
                            {"supersampling", a.supersampling},
                            {"triangles", scene.triangleCount()},
                            {"rays", r.rays},
                            {"uncovered_pixels", r.uncovered},
                            {"depth_range_m", {near, far}},
                            {"depth_mm_saturated", saturated},
                            {"build_ms", build_ms},
                            {"render_ms", render_ms}};
  sim::writeFileAtomic(path("render.json"), j.dump(2) + "\n");
  std::printf("render: %d x %d, %ld rays in %.2f ms (scene built in %.2f ms), depth %.3f..%.3f m, %ld pixels see "
              "nothing (files in %s)\n",
              width, height, r.rays, render_ms, build_ms, near, far, r.uncovered, a.out.c_str());
  return 0;
}

}  // namespace

void addRenderCommand(CLI::App& root, Run& run) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* c = root.add_subcommand(
      "render", "Ray-cast one view of a YAML scene: image.png, depth_mm.png (16-bit millimetres), depth.pfm "
                "(float metres), depth_colour.png, object_id.png (id + 1) and render.json");
  c->add_option("--scene", args->scene, "YAML scene file (docs/scene-format.md)")->required();
  c->add_option("--pose", args->pose, "cMo, the scene's frame in the camera frame: tx,ty,tz,rx,ry,rz (m, deg)")
      ->capture_default_str();
  c->add_option("--out", args->out, "Output folder")->capture_default_str();
  c->add_option("--camera", args->camera, "Intrinsics px,py,u0,v0")->capture_default_str();
  c->add_option("--image-size", args->image_size, "Image size WxH in pixels")->capture_default_str();
  c->add_option("--supersampling", args->supersampling, "k x k rays per pixel, averaged (1..16)")->capture_default_str();
  c->add_option("--background", args->background, "Grey level where nothing is hit (0..255)")->capture_default_str();
  c->add_option("--threads", args->threads, "Threads (0: all cores)")->capture_default_str();
  c->callback([&run, args] { run = [args] { return runRender(*args); }; });
}

}  // namespace histvs::cli
