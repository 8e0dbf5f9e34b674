// histvs fidelity: the analytic histogram Jacobians against finite
// differences of re-rendered images (sim/scenarios/fidelity.hpp), over a sweep of
// forms, windows and the settings that change the answer.
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "histvs/error.hpp"
#include "histvs_sim/files/atomic_file.hpp"
#include "histvs_sim/render/texture.hpp"
#include "histvs_sim/scenarios/fidelity.hpp"
#include "histvs_sim/scenarios/scenario.hpp"
#include "histvs_sim/studies/study_folder.hpp"
#include "histvs_sim/studies/study_runner.hpp"

namespace histvs::cli {

namespace {

struct FidelityArgs {
  std::string scenario = "paper-6dof";
  std::string out = "out/fidelity";
  int bins = 16;
  double step = 4;
  bool quiet = false;
};

struct Config {
  std::string texture;  // klimt | procedural
  JacobianForm form;
  WindowShape window;
  GradientFilter gradient;
  int supersampling;
  double prefilter;
  bool off_goal;
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

std::vector<Config> sweep() {
  std::vector<Config> c;
  for (const char* tex : {"klimt", "procedural"})
    for (bool off : {false, true}) {
      for (JacobianForm f : {JacobianForm::spline, JacobianForm::kernel})
        for (WindowShape w : {WindowShape::cell, WindowShape::gaussian, WindowShape::cos2})
          c.push_back({tex, f, w, GradientFilter::central, 1, 0.0, off});
      if (off) continue;
      // What moves the paper's form: filter, supersampling, pre-filtering.
      for (GradientFilter g : {GradientFilter::sobel, GradientFilter::visp7})
        c.push_back({tex, JacobianForm::spline, WindowShape::gaussian, g, 1, 0.0, false});
      for (int ss : {2, 4}) c.push_back({tex, JacobianForm::spline, WindowShape::gaussian, GradientFilter::central, ss, 0.0, false});
      for (double b : {1.0, 2.0, 3.0})
        c.push_back({tex, JacobianForm::spline, WindowShape::gaussian, GradientFilter::central, 1, b, false});
    }
  return c;
}

int runFidelity(const FidelityArgs& a) {
  const sim::Scenario s = sim::scenario(a.scenario);
  const std::vector<Config> configs = sweep();
  std::vector<sim::StudyJob> jobs;
  for (std::size_t i = 0; i < configs.size(); ++i) {
    const Config c = configs[i];
    jobs.push_back({static_cast<int>(i), [=] {
                      sim::FidelityCase fc;
                      sim::PlanarScene scene;
                      scene.texture = c.texture == "klimt" ? sim::defaultTexture() : sim::proceduralTexture(640, 480, 7);
                      scene.width_m = s.scene.plane_width_m;
                      scene.height_m = s.scene.plane_height_m;
                      sim::RenderOptions render;
                      render.supersampling = c.supersampling;
                      fc.renderer = std::make_shared<sim::PlanarRenderer>(std::move(scene), render);
                      fc.camera = s.scene.camera;
                      fc.width = s.scene.width;
                      fc.height = s.scene.height;
                      fc.distance_m = s.scene.distance_m;
                      fc.prefilter_sigma = c.prefilter;
                      fc.step_pixels = a.step;
                      if (c.off_goal) {
                        Vector6d r;
                        r << 0.003, -0.002, 0.004, 0.3 * M_PI / 180, -0.2 * M_PI / 180, 0.4 * M_PI / 180;
                        fc.cdMc = poseFromVector(r);
                      }
                      HistogramGridOptions o;
                      o.bins = a.bins;
                      o.jacobian = c.form;
                      o.window = c.window;
                      o.gradient = c.gradient;
                      const sim::FidelityReport r = sim::measureFidelity(fc, o);
                      sim::StudyRow row{{"run", std::to_string(i)},
                                        {"texture", c.texture},
                                        {"pose", c.off_goal ? "off-goal" : "goal"},
                                        {"jacobian", toString(c.form)},
                                        {"window", toString(c.window)},
                                        {"gradient", toString(c.gradient)},
                                        {"supersampling", std::to_string(c.supersampling)},
                                        {"prefilter_px", fmt(c.prefilter)},
                                        {"overall_cos", fmt(r.overall_bins.cosine)},
                                        {"overall_ratio", fmt(r.overall_bins.norm_ratio)},
                                        {"dp_overall_cos", fmt(r.overall_dp.cosine)},
                                        {"dp_overall_ratio", fmt(r.overall_dp.norm_ratio)}};
                      const char* axes[] = {"tx", "ty", "tz", "wx", "wy", "wz"};
                      for (int j = 0; j < 6; ++j) {
                        row.emplace_back(std::string("cos_") + axes[j], fmt(r.bins[j].cosine));
                        row.emplace_back(std::string("ratio_") + axes[j], fmt(r.bins[j].norm_ratio));
                      }
                      return row;
                    }});
  }
  // Measured afresh each time (no study.json to resume against), by one
  // writer at a time.
  const sim::StudyFolder folder(a.out, nullptr);
  std::filesystem::remove(folder.path("runs.log"));
  sim::StudyOptions so;
  so.quiet = a.quiet;
  so.label = "fidelity";
  const sim::StudyOutcome out = sim::runStudy(folder, jobs, so);
  std::printf("%-10s %-8s %-6s %-8s %-7s ss blur | bin-residual J: cos  ratio\n", "texture", "pose", "form", "window",
              "filter");
  for (const sim::StudyRow& r : out.rows)
    std::printf("%-10s %-8s %-6s %-8s %-7s %2s %4s | %s %s\n", sim::field(r, "texture").c_str(),
                sim::field(r, "pose").c_str(), sim::field(r, "jacobian").c_str(), sim::field(r, "window").c_str(),
                sim::field(r, "gradient").c_str(), sim::field(r, "supersampling").c_str(),
                sim::field(r, "prefilter_px").c_str(), sim::field(r, "overall_cos").c_str(),
                sim::field(r, "overall_ratio").c_str());
  std::printf("results in %s/results.csv\n", a.out.c_str());
  return out.interrupted ? 130 : 0;
}

}  // namespace

void addFidelityCommand(CLI::App& root, Run& run) {
  auto a = std::make_shared<FidelityArgs>();
  CLI::App* c = root.add_subcommand(
      "fidelity", "Analytic histogram Jacobians against finite differences of re-rendered images, over a sweep");
  c->add_option("--scenario", a->scenario, "Scene and camera of this preset")->capture_default_str();
  c->add_option("--bins", a->bins, "Histogram bins")->capture_default_str();
  c->add_option("--step", a->step, "Finite-difference step, as mean image motion in pixels")->capture_default_str();
  c->add_option("--out", a->out, "Output folder")->capture_default_str();
  c->add_flag("--quiet", a->quiet, "No progress line");
  c->callback([&run, a] { run = [a] { return runFidelity(*a); }; });
}

}  // namespace histvs::cli
