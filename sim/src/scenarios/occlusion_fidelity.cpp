#include "histvs_sim/scenarios/occlusion_fidelity.hpp"

#include <numbers>

#include "histvs/error.hpp"
#include "histvs_sim/raycast/raycast_renderer.hpp"

namespace histvs::sim {

std::string DepthVariant::name() const {
  std::string s = toString(mode);
  if (mode == DepthMode::constant || edge_radius < 0) return s;
  return s + (edge_radius == 0 ? "-raw" : "-r" + std::to_string(edge_radius));
}

DepthVariant parseDepthVariant(const std::string& text) {
  for (DepthMode m : {DepthMode::constant, DepthMode::exact, DepthMode::desired}) {
    const std::string base = toString(m);
    if (text == base) return {m, -1};
    if (m == DepthMode::constant || text.rfind(base + "-", 0) != 0) continue;
    const std::string tail = text.substr(base.size() + 1);
    if (tail == "raw") return {m, 0};
    const bool digits = tail.size() >= 2 && tail.size() <= 3 && tail[0] == 'r' &&
                        tail.find_first_not_of("0123456789", 1) == std::string::npos;
    if (digits && std::stoi(tail.substr(1)) >= 1 && std::stoi(tail.substr(1)) <= 16)
      return {m, std::stoi(tail.substr(1))};
  }
  detail::fail("Unknown depth variant '", text,
               "'; expected constant, exact, desired, or exact/desired followed by -raw (no edge rule) or -r1..-r16 "
               "(edge radius).");
}

FidelityCase fidelityCaseFor(const OcclusionFidelityCase& oc) {
  FidelityCase c;
  c.renderer = std::make_shared<RaycastRenderer>(
      std::make_shared<const RaycastScene>(occlusionScene(oc.scene, oc.distance_m), 1), RaycastOptions{1, 0, 1});
  c.camera = {386.0, 386.0, 160.0, 120.0};
  c.distance_m = oc.distance_m;
  if (oc.off_goal) {
    const double deg = std::numbers::pi / 180;
    Vector6d r;
    r << 0.004, -0.003, 0.005, 0.3 * deg, -0.2 * deg, 0.4 * deg;
    c.cdMc = poseFromVector(r);
  }
  c.depth = oc.depth.mode;
  if (oc.depth.edge_radius >= 0) c.depth_edges.edge_radius = c.depth_edges.desired_edge_radius = oc.depth.edge_radius;
  return c;
}

OcclusionFidelityResult measureOcclusionFidelity(const OcclusionFidelityCase& oc) {
  const FidelityCase c = fidelityCaseFor(oc);
  OcclusionFidelityResult r;
  HistogramGridOptions grid;
  grid.bins = 16;
  r.histogram = measureFidelity(c, grid);
  FidelityCase one_pixel = c;
  one_pixel.step_pixels = 1;
  r.photometric = measurePhotometricFidelity(one_pixel, PhotometricOptions{});
  return r;
}

}  // namespace histvs::sim
