// histvs fidelity-depth: the interaction matrices on scenes with large depth
// jumps (objects before a wall, a slanted wall or nothing), per depth
// variant, against finite differences of re-rendered images
// (sim/scenarios/occlusion_fidelity.hpp).
#include <cstdio>
#include <filesystem>
#include <memory>

#include "commands.hpp"
#include "histvs_sim/files/atomic_file.hpp"
#include "histvs_sim/scenarios/occlusion_fidelity.hpp"
#include "histvs_sim/studies/study_folder.hpp"
#include "histvs_sim/studies/study_runner.hpp"

namespace histvs::cli {

namespace {

struct Args {
  std::vector<std::string> backdrops{"wall", "slanted", "nothing"};
  std::vector<double> ratios{1.5, 3, 10, 30};
  std::vector<std::string> variants{"constant", "exact", "exact-raw", "desired", "desired-raw"};
  double distance = 0.5;
  std::string out = "out/fidelity-depth";
  bool quiet = false;
};

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.4f", v);
  return b;
}

int runOcclusionFidelity(const Args& a) {
  std::vector<sim::Backdrop> backdrops;
  for (const std::string& b : a.backdrops) backdrops.push_back(sim::parseBackdrop(b));
  std::vector<sim::DepthVariant> variants;
  for (const std::string& v : a.variants) variants.push_back(sim::parseDepthVariant(v));
  std::vector<sim::StudyJob> jobs;
  int id = 0;
  for (const sim::OcclusionSceneSpec& scene : sim::occlusionFamilies(backdrops, a.ratios))
    for (bool off : {false, true})
      for (const sim::DepthVariant& v : variants) {
        const sim::OcclusionFidelityCase c{scene, a.distance, off, v};
        const int run = id++;
        jobs.push_back({run, [c, run] {
                          const sim::OcclusionFidelityResult r = sim::measureOcclusionFidelity(c);
                          sim::StudyRow row{{"run", std::to_string(run)},
                                            {"scene", c.scene.name()},
                                            {"backdrop", toString(c.scene.backdrop)},
                                            {"depth_ratio", fmt(c.scene.depth_ratio)},
                                            {"objects", c.scene.textured_objects ? "textured" : "flat"},
                                            {"pose", c.off_goal ? "off-goal" : "goal"},
                                            {"depth", c.depth.name()},
                                            {"histogram_cos", fmt(r.histogram.overall_bins.cosine)},
                                            {"histogram_ratio", fmt(r.histogram.overall_bins.norm_ratio)},
                                            {"photometric_cos", fmt(r.photometric.overall.cosine)},
                                            {"photometric_ratio", fmt(r.photometric.overall.norm_ratio)}};
                          const char* axes[] = {"tx", "ty", "tz", "wx", "wy", "wz"};
                          for (int j = 0; j < 6; ++j) {
                            row.emplace_back(std::string("histogram_cos_") + axes[j], fmt(r.histogram.bins[j].cosine));
                            row.emplace_back(std::string("histogram_ratio_") + axes[j],
                                             fmt(r.histogram.bins[j].norm_ratio));
                            row.emplace_back(std::string("photometric_cos_") + axes[j],
                                             fmt(r.photometric.axis[j].cosine));
                            row.emplace_back(std::string("photometric_ratio_") + axes[j],
                                             fmt(r.photometric.axis[j].norm_ratio));
                          }
                          return row;
                        }});
      }
  // Measured afresh each time (no study.json to resume against), by one
  // writer at a time.
  const sim::StudyFolder folder(a.out, nullptr);
  // The desired view of each scene, to see what was measured.
  for (const sim::OcclusionSceneSpec& scene : sim::occlusionFamilies(backdrops, a.ratios)) {
    sim::FidelityCase fc = sim::fidelityCaseFor({scene, a.distance, false, {}});
    sim::Rendering r;
    fc.renderer->render(poseFromVector((Vector6d() << 0, 0, a.distance, 0, 0, 0).finished()), fc.camera, fc.width,
                        fc.height, r);
    sim::writeImageAtomic(folder.path("view-" + scene.name() + ".png"), r.image);
  }
  std::filesystem::remove(folder.path("runs.log"));
  sim::StudyOptions so;
  so.quiet = a.quiet;
  so.label = "fidelity-depth";
  const sim::StudyOutcome out = sim::runStudy(folder, jobs, so);
  std::printf("%-22s %-8s %-12s | histogram J: cos  ratio | photometric L: cos  ratio\n", "scene", "pose", "depth");
  for (const sim::StudyRow& r : out.rows)
    std::printf("%-22s %-8s %-12s | %s %s | %s %s\n", sim::field(r, "scene").c_str(), sim::field(r, "pose").c_str(),
                sim::field(r, "depth").c_str(), sim::field(r, "histogram_cos").c_str(),
                sim::field(r, "histogram_ratio").c_str(), sim::field(r, "photometric_cos").c_str(),
                sim::field(r, "photometric_ratio").c_str());
  std::printf("results in %s/results.csv\n", a.out.c_str());
  return out.interrupted ? 130 : 0;
}

}  // namespace

void addOcclusionFidelityCommand(CLI::App& root, Run& run) {
  auto a = std::make_shared<Args>();
  CLI::App* c = root.add_subcommand(
      "fidelity-depth",
      "Interaction matrices on scenes with large depth jumps, per depth variant, against re-rendered images");
  c->add_option("--backdrops", a->backdrops, "wall, slanted, nothing")->delimiter(',');
  c->add_option("--ratios", a->ratios, "Wall depth over object depth")->delimiter(',');
  c->add_option("--variants", a->variants,
                "constant, exact, desired; exact-raw, desired-raw without the edge rule; exact-r2.. other radii")
      ->delimiter(',');
  c->add_option("--distance", a->distance, "Camera to the objects (m); the constant Z")->capture_default_str();
  c->add_option("--out", a->out, "Output folder")->capture_default_str();
  c->add_flag("--quiet", a->quiet, "No progress line");
  c->callback([&run, a] { run = [a] { return runOcclusionFidelity(*a); }; });
}

}  // namespace histvs::cli
