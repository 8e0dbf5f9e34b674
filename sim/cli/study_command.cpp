// histvs study compare | depth | merge: Monte-Carlo studies over many
// closed-loop runs, spread over the cores, resumable and shardable
// (study_runner.hpp), with their figures drawn by scripts/plot_study.py.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include "commands.hpp"
#include "histvs/error.hpp"
#include "histvs_sim/files/atomic_file.hpp"
#include "histvs_sim/files/method_files.hpp"
#include "histvs_sim/plant/conditions.hpp"
#include "histvs_sim/studies/compare_study.hpp"
#include "histvs_sim/studies/depth_study.hpp"
#include "histvs_sim/studies/servo_run_row.hpp"
#include "histvs_sim/studies/study_folder.hpp"
#include "parse.hpp"
#include "plot_script.hpp"
#include "robot_options.hpp"
#include "submit_command.hpp"

namespace histvs::cli {

namespace {

// What every study command shares on the command line.
struct CommonArgs {
  std::string out;
  std::string shard = "1/1";
  int threads = 2;
  bool quiet = false;
  bool no_plots = false;
  bool dry_run = false;
};

// The scene options histvs servo also takes (scene_overrides.hpp), as given.
struct SceneArgs {
  sim::SceneOverrides overrides;
  std::string plane_size, camera, image_size;
  // The overrides with the compound values parsed and the paths absolute.
  sim::SceneOverrides resolved() const {
    sim::SceneOverrides o = overrides;
    if (!plane_size.empty()) std::tie(o.plane_width_m, o.plane_height_m) = parseRealSize("--plane-size", plane_size);
    if (!camera.empty()) o.camera = parseCamera("--camera", camera);
    if (!image_size.empty()) std::tie(o.width, o.height) = parseIntSize("--image-size", image_size);
    return o.resolved();
  }
};

struct CompareArgs {
  sim::CompareOptions study;
  std::string methods;
  std::vector<std::string> method_files;
  std::shared_ptr<RobotArgs> robot = std::make_shared<RobotArgs>();
  SceneArgs scene;
  CommonArgs common{"out/compare"};
  // --max-translation or --max-rotation on the command line: they bound
  // ball draws only, and a look-at study refuses them rather than ignore them.
  bool ball_bounds_given = false;
};

struct DepthArgs {
  sim::DepthStudyOptions study;
  std::vector<std::string> modes;
  SceneArgs scene;
  CommonArgs common{"out/depth"};
};

// A study as its study.json describes it: the summary of its rows and the
// number of runs it has in all.
struct StudyKind {
  std::function<nlohmann::json(const std::vector<sim::StudyRow>&)> summary;
  std::size_t runs = 0;
};

StudyKind kindOf(const nlohmann::json& opts) {
  const std::string study = opts.value("study", "");
  if (study == "compare") {
    const sim::CompareOptions o = sim::compareOptionsFromJson(opts);
    return {[o](const std::vector<sim::StudyRow>& rows) { return sim::compareSummary(rows, o); },
            static_cast<std::size_t>(o.draws) * sim::studyMethodNames(o).size() * o.conditions.size() * o.scales.size()};
  }
  if (study == "depth") {
    const sim::DepthStudyOptions o = sim::depthStudyOptionsFromJson(opts);
    return {[o](const std::vector<sim::StudyRow>& rows) { return sim::depthStudySummary(rows, o); },
            sim::depthStudyRunCount(o)};
  }
  detail::fail("Unknown study '", study, "' in study.json; expected compare or depth.");
}

std::vector<std::string> splitList(const std::string& s) {
  std::vector<std::string> out;
  std::size_t start = 0;
  while (start <= s.size()) {
    const std::size_t end = s.find(',', start);
    const std::string item = s.substr(start, end == std::string::npos ? std::string::npos : end - start);
    if (!item.empty()) out.push_back(item);
    if (end == std::string::npos) break;
    start = end + 1;
  }
  return out;
}

nlohmann::json readJson(const std::filesystem::path& p) {
  std::ifstream in(p);
  if (!in) detail::fail("Cannot read '", p.string(), "'.");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    detail::fail("'", p.string(), "' is not valid JSON: ", e.what());
  }
}

void printTable(const nlohmann::json& summary) {
  std::printf("%-24s %6s %8s %8s %10s\n", "method", "runs", "success", "precise", "median it");
  for (const auto& [name, m] : summary["methods"].items()) {
    const auto& med = m["median_iterations_of_successes"];
    std::printf("%-24s %6d %8d %8d %10s\n", name.c_str(), m["draws"].get<int>(), m["success"].get<int>(),
                m["precise"].get<int>(), med.is_null() ? "-" : std::to_string(med.get<int>()).c_str());
  }
}

// Draws the figures with plot_study.py (plot_script.hpp); a study without
// figures is still complete.
void plot(const std::filesystem::path& dir) { runPlotScript("plot_study.py", {dir.string()}, "histvs study"); }

int runAny(const nlohmann::json& opts, const std::vector<sim::StudyJob>& jobs, const CommonArgs& c,
           const std::string& label) {
  const sim::Shard shard = sim::parseShard(c.shard);
  // What study submit asks before it writes any job script: the options are
  // valid, and how many runs there are to split.
  if (c.dry_run) {
    std::printf("%s\n", nlohmann::json{{"study", opts}, {"runs", kindOf(opts).runs}}.dump(2).c_str());
    return 0;
  }
  const StudyKind kind = kindOf(opts);
  // Held until the study is written, its figures drawn: one writer at a time.
  const sim::StudyFolder folder(c.out, opts);
  sim::StudyOptions so;
  so.threads = c.threads;
  so.shard = shard;
  so.quiet = c.quiet;
  so.label = label;
  const sim::StudyOutcome out = sim::runStudy(folder, jobs, so);
  const nlohmann::json summary = kind.summary(out.rows);
  sim::writeFileAtomic(folder.path("summary.json"), summary.dump(2) + "\n");
  if (out.failed > 0)
    std::fprintf(stderr, "histvs %s: %d of %zu runs failed (stop_reason error, their sentences in results.csv's "
                         "message column).\n", label.c_str(), out.failed, out.rows.size());
  if (out.interrupted) {
    std::fprintf(stderr, "histvs study: interrupted after %d runs; rerun the same command to resume.\n", out.ran);
    return 130;
  }
  printTable(summary);
  if (!c.no_plots) plot(c.out);
  std::printf("results in %s (results.csv, summary.json, figures)\n", c.out.c_str());
  return 0;
}

int runCompare(CompareArgs a) {
  a.study.overrides = a.scene.resolved();
  // Method files alone run alone: a study of a tuned method names its peers.
  if (!a.methods.empty())
    a.study.methods = splitList(a.methods);
  else if (a.method_files.empty())
    a.study.methods = sim::defaultMethods(a.study.colour);
  for (const std::string& path : a.method_files) {
    Method m = sim::readMethodFile(path);
    m.name = std::filesystem::path(path).stem().string();
    a.study.custom_methods.push_back(std::move(m));
  }
  a.study.robot = a.robot->resolved();
  a.study.conditions = sim::expandConditions(a.study.conditions);
  if (a.study.draws_kind == "look-at" && a.ball_bounds_given)
    detail::fail("--max-translation and --max-rotation bound ball draws; look-at draws are set by the desired "
                 "distance, --scales and --max-roll (docs/basin.md).");
  a.study.validate();
  return runAny(sim::toJson(a.study), sim::compareJobs(a.study), a.common, "study compare");
}

int runDepth(DepthArgs a) {
  a.study.overrides = a.scene.resolved();
  if (!a.modes.empty()) {
    a.study.modes.clear();
    for (const std::string& m : a.modes) a.study.modes.push_back(parse<DepthMode>(m));
  }
  a.study.validate();
  return runAny(sim::toJson(a.study), sim::depthStudyJobs(a.study), a.common, "study depth");
}

int runMerge(const std::string& out, const std::vector<std::string>& inputs, bool no_plots) {
  if (inputs.empty()) detail::fail("study merge needs at least one shard folder.");
  nlohmann::json opts;
  std::map<int, sim::StudyRow> rows;
  for (const std::string& in : inputs) {
    const nlohmann::json o = readJson(std::filesystem::path(in) / "study.json");
    if (opts.is_null())
      opts = o;
    else if (o != opts)
      detail::fail("Shard '", in, "' belongs to a different study than '", inputs.front(), "'.");
    for (sim::StudyRow& r : sim::readRows((std::filesystem::path(in) / "results.csv").string()))
      rows[std::stoi(sim::field(r, "run"))] = std::move(r);
  }
  std::vector<sim::StudyRow> all;
  for (auto& [id, r] : rows) all.push_back(std::move(r));
  sim::settleMessages(all);
  const StudyKind kind = kindOf(opts);
  const sim::StudyFolder folder(out, opts);
  folder.remove("summary.json");  // as runStudy does: a summary.json is its results.csv's
  sim::writeFileAtomic(folder.path("results.csv"), sim::rowsToCsv(all));
  const nlohmann::json summary = kind.summary(all);
  sim::writeFileAtomic(folder.path("summary.json"), summary.dump(2) + "\n");
  if (all.size() != kind.runs)
    std::fprintf(stderr, "histvs study merge: %zu of %zu runs present (missing shards or unfinished runs).\n",
                 all.size(), kind.runs);
  printTable(summary);
  if (!no_plots) plot(out);
  return all.size() == kind.runs ? 0 : 1;
}

void addCommon(CLI::App* c, CommonArgs& a) {
  c->add_option("--threads", a.threads, "Runs in parallel")->capture_default_str();
  c->add_option("--shard", a.shard, "Run only shard k of N (k/N, 1-based)")->capture_default_str();
  c->add_option("--out", a.out, "Output folder")->capture_default_str();
  c->add_flag("--quiet", a.quiet, "No progress line");
  c->add_flag("--no-plots", a.no_plots, "Do not draw the figures");
  c->add_flag("--dry-run", a.dry_run,
              "Validate the options, print the study's definition and run count as JSON, run nothing");
}

// --texture, --scene, --camera, --image-size (and for study compare the
// distance and plane size): the user's scene in place of the study's.
void addSceneOptions(CLI::App* c, SceneArgs& a, bool planar) {
  c->add_option("--texture", a.overrides.texture,
                planar ? "Texture image file, grey or colour, on the scenario's plane in place of its own"
                       : "Texture image file, grey or colour, on the families' planes and walls in place of Klimt");
  c->add_option("--scene", a.overrides.scene,
                planar ? "A YAML scene for the ray caster (docs/scene-format.md) in place of the scenario's; the "
                         "desired camera looks at its origin along +z from --distance"
                       : "A YAML scene (docs/scene-format.md) in place of the families; the desired camera looks at "
                         "its origin along +z from --distance");
  if (planar) {
    c->add_option("--distance", a.overrides.distance_m,
                  "Desired camera to scene distance (m; default: the scenario's); the constant depth follows it");
    c->add_option("--plane-size", a.plane_size, "Plane size WxH in metres (default: the scenario's)");
  }
  c->add_option("--camera", a.camera, "Intrinsics px,py,u0,v0 (default: the scenario's)");
  c->add_option("--image-size", a.image_size, "Image size WxH in pixels (default: the scenario's)");
}

std::string joined(const std::vector<double>& v) {
  std::string s;
  for (double x : v) {
    if (!s.empty()) s += ',';
    s += sim::csvNumber(x);
  }
  return s;
}

}  // namespace

void addStudyCommand(CLI::App& root, Run& run) {
  CLI::App* study = root.add_subcommand("study", "Monte-Carlo studies over many closed-loop runs");
  study->require_subcommand(1);

  auto a = std::make_shared<CompareArgs>();
  CLI::App* c = study->add_subcommand("compare", "Servo methods side by side from the same random offsets");
  c->footer("Methods:\n" + describeMethods() + "Conditions:\n" + sim::describeConditions());
  c->add_option("--scenario", a->study.scenario, "Scene, camera and desired pose from this preset")->capture_default_str();
  c->add_option("--draws", a->study.draws, "Random initial offsets")->capture_default_str();
  c->add_option("--seed", a->study.seed, "Seed of the draws")->capture_default_str();
  CLI::Option* max_t =
      c->add_option("--max-translation", a->study.max_translation_m, "Translation uniform in a ball of this radius (m)")
          ->capture_default_str();
  CLI::Option* max_r =
      c->add_option("--max-rotation", a->study.max_rotation_deg, "Rotation angle uniform up to this (deg)")
          ->capture_default_str();
  c->add_option("--draws-kind", a->study.draws_kind,
                "ball: offsets in a ball (--max-translation, --max-rotation); look-at: the camera uniform within "
                "+-d in x, y and +-d/4 in z of the desired one (d its distance), looking at a point of the scene "
                "0.13 d to 0.53 d from its centre, rolled by up to --max-roll (docs/basin.md)")
      ->capture_default_str();
  c->add_option("--max-roll", a->study.max_roll_deg, "Look-at draws: roll about the optical axis uniform in +-this (deg)")
      ->capture_default_str();
  c->add_option("--methods", a->methods,
                "Comma-separated methods (default: those that fit the camera: every grey method, and with --colour "
                "the colour ones too)");
  c->add_option("--method-file", a->method_files,
                "A method of your own (a method JSON, a run's summary.json or a --dry-run's output), run under its "
                "file's stem after --methods; repeat for several. Without --methods only the files run");
  c->add_option("--max-iterations", a->study.max_iterations, "Iteration limit per run")->capture_default_str();
  c->add_option("--workspace-radius", a->study.workspace_radius_m,
                "Each run's workspace radius around its start (m; 0: none; histvs servo --help, docs/real-robot.md)")
      ->capture_default_str();
  c->add_option("--roll-search", a->study.roll_search,
                "Each run's roll searches at a stall (0: never; histvs servo --help, docs/derivation.md [roll-search])")
      ->capture_default_str();
  c->add_option("--conditions", a->study.conditions, "Comma-separated conditions (below), combinations A+B, or pairs")
      ->delimiter(',')
      ->default_str("nominal");
  c->add_option("--offset-frame", a->study.offset_frame,
                 "camera: draws are c*Mc, rotating about the camera centre; object: draws perturb cMo, rotating "
                 "about the object's origin as ViSP's example does")
      ->capture_default_str();
  c->add_option("--scales", a->study.scales, "Offset scales: each draw is repeated at these multiples")
      ->delimiter(',')
      ->default_str("1");
  c->add_flag("--colour", a->study.colour,
              "A colour camera for every run: the scene in colour (the colour Klimt, Klimt.ppm, by default)");
  addSceneOptions(c, a->scene, true);
  addRobotOptions(c, a->robot);
  addCommon(c, a->common);
  c->callback([&run, a, max_t, max_r] {
    a->ball_bounds_given = max_t->count() + max_r->count() > 0;
    run = [a] { return runCompare(*a); };
  });

  auto d = std::make_shared<DepthArgs>();
  CLI::App* dc = study->add_subcommand(
      "depth", "How far constant depth holds: ray-cast reliefs and boxes of growing height, depth modes x features");
  dc->add_option("--relief-ratios", d->study.relief_ratios, "Relief amplitudes over the mean depth")
      ->delimiter(',')
      ->default_str(joined(d->study.relief_ratios));
  dc->add_option("--object-ratios", d->study.object_ratios, "Box heights over the mean depth")
      ->delimiter(',')
      ->default_str(joined(d->study.object_ratios));
  dc->add_option("--distance", d->study.distance_m, "Desired camera to mean plane (m)")->capture_default_str();
  dc->add_option("--relief-frequency", d->study.relief_frequency_per_m, "Relief cycles per metre")
      ->capture_default_str();
  dc->add_option("--draws", d->study.draws, "Random initial offsets per scene")->capture_default_str();
  dc->add_option("--seed", d->study.seed, "Seed of the draws")->capture_default_str();
  dc->add_option("--max-translation", d->study.max_translation_m, "Translation uniform in a ball of this radius (m)")
      ->capture_default_str();
  dc->add_option("--max-rotation", d->study.max_rotation_deg, "Rotation angle uniform up to this (deg)")
      ->capture_default_str();
  dc->add_option("--modes", d->modes, "Depth modes: constant, exact, desired (default: all)")->delimiter(',');
  dc->add_option("--features", d->study.features, "histogram, photometric (default: both)")->delimiter(',');
  dc->add_option("--max-iterations", d->study.max_iterations, "Iteration limit per run")->capture_default_str();
  dc->add_option("--families", d->study.families,
                 "Scene families: relief, box; objects floating before a wall, slanted (wall), nothing")
      ->delimiter(',')
      ->default_str("relief,box");
  dc->add_option("--wall-ratios", d->study.wall_ratios, "Wall depth over object depth")
      ->delimiter(',')
      ->default_str(joined(d->study.wall_ratios));
  dc->add_option("--occlusion-distance", d->study.occlusion_distance_m, "Desired camera to the floating objects (m)")
      ->capture_default_str();
  dc->add_option("--depth-edge-radius", d->study.depth_edge_radius,
                 "Occlusion-edge rule radius of both map modes (docs/derivation.md section 12; 0: off; -1: defaults 1 and 6)")
      ->capture_default_str();
  addSceneOptions(dc, d->scene, false);
  addCommon(dc, d->common);
  dc->callback([&run, d] { run = [d] { return runDepth(*d); }; });

  auto out = std::make_shared<std::string>("out/merged");
  auto inputs = std::make_shared<std::vector<std::string>>();
  auto no_plots = std::make_shared<bool>(false);
  CLI::App* m = study->add_subcommand("merge", "Combine shard folders into what an unsplit run writes");
  m->add_option("--out", *out, "Output folder")->capture_default_str();
  m->add_flag("--no-plots", *no_plots, "Do not draw the figures");
  m->add_option("shards", *inputs, "Shard output folders")->required();
  m->callback([&run, out, inputs, no_plots] {
    run = [out, inputs, no_plots] { return runMerge(*out, *inputs, *no_plots); };
  });

  addSubmitCommands(*study, run);
}

}  // namespace histvs::cli
