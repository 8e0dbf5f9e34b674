#pragma once
// The re-rendering fidelity case of a test view (histvs_sim/scenarios/fidelity.hpp)
// and the one line each fidelity test prints of its report.
#include <cstdio>
#include <memory>
#include <string>

#include "histvs_sim/scenarios/fidelity.hpp"
#include "test_scenes.hpp"

namespace histvs::test {

// Finite differences of images re-rendered by the planar renderer, at the
// camera displaced by cdMc from the view's desired pose.
inline sim::FidelityCase fidelityCase(const SimView& view, const Pose& cdMc, double step_pixels = 4) {
  sim::FidelityCase c;
  c.renderer = std::make_shared<sim::PlanarRenderer>(view.scene, view.render);
  c.camera = view.camera;
  c.distance_m = view.distance;
  c.cdMc = cdMc;
  c.step_pixels = step_pixels;
  return c;
}

// Cosine and norm ratio per axis of the bin residuals' Jacobian, then
// overall for the bin residuals and for the distance terms.
inline void printFidelity(const std::string& label, const sim::FidelityReport& r) {
  std::printf("  %s | bin-residual J cos/ratio per axis:", label.c_str());
  for (const auto& a : r.bins) std::printf(" %.2f/%.2f", a.cosine, a.norm_ratio);
  std::printf(" | overall %.3f/%.3f (dp/dr %.3f/%.3f)\n", r.overall_bins.cosine, r.overall_bins.norm_ratio,
              r.overall_dp.cosine, r.overall_dp.norm_ratio);
}

}  // namespace histvs::test
