// histvs servo: one closed-loop run on a preset, with every part of it (the
// scene, the method, the stopping rules, the perturbations) changeable from
// the command line, writing its report.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <iostream>
#include <memory>
#include <sstream>
#include <opencv2/core.hpp>

#include "commands.hpp"
#include "difference_image.hpp"
#include "histvs/error.hpp"
#include "histvs/method_file.hpp"
#include "histvs/report.hpp"
#include "histvs_sim/files/atomic_file.hpp"
#include "histvs/io/depth_map_file.hpp"
#include "histvs_sim/files/method_files.hpp"
#include "histvs_sim/files/resource_error.hpp"
#include "histvs_sim/plant/conditions.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/scenarios/scenario.hpp"
#include "histvs_sim/scenarios/scenario_run.hpp"
#include "histvs_sim/studies/output_folder.hpp"
#include "parse.hpp"
#include "robot_options.hpp"

namespace histvs::cli {

namespace {

using Edit = std::function<void(sim::Scenario&)>;

struct ServoArgs {
  std::string scenario = "paper-6dof";
  std::string out = "out/servo";
  std::string method, method_file, save_method;
  // A measured depth map of the desired view, loaded once the scene is known
  // (histvs/io/depth_map_file.hpp).
  std::string desired_depth, depth_size;
  double depth_scale = 0;
  bool depth_scale_given = false;
  bool quiet = false;
  bool dry_run = false;
  bool list_options = false;
  std::shared_ptr<RobotArgs> robot = std::make_shared<RobotArgs>();
  // One per option given, in the order the options are defined below (the
  // order CLI11 runs their callbacks in), applied after the preset and
  // --method.
  std::vector<Edit> edits;
};

// "a | b | c" for a help text.
template <class E>
std::string choices() {
  return join(names<E>(), " | ");
}

// Applies `f` to the options of kind T of every stage that runs that kind
// (method.hpp's editFeatures): an option that sets a kind the method does
// not have is an error, not a silent no-op.
template <class T>
void forFeatures(sim::Scenario& s, const char* option, const std::function<void(T&)>& f) {
  editFeatures<T>(s.method, std::string("Option ") + option, f);
}

void forGrids(sim::Scenario& s, const char* option, const std::function<void(HistogramGridOptions&)>& f) {
  editGrids(s.method, std::string("Option ") + option, f);
}

void forMi(sim::Scenario& s, const char* option, const std::function<void(MutualInformationOptions&)>& f) {
  forFeatures<MutualInformationServoOptions>(s, option, [&](MutualInformationServoOptions& o) { f(o); });
}

// --finish none | photometric | zncc (method.hpp's setFinish).
void setFinish(sim::Scenario& s, const std::string& finish) {
  if (finish == "none")
    histvs::setFinish(s.method, std::nullopt);
  else if (finish == "photometric" || finish == "zncc")
    histvs::setFinish(s.method, parse<StageKind>(finish));
  else
    detail::fail("Option --finish must be none, photometric or zncc, got '", finish, "'.");
}

// --coarse-sigma S (method.hpp's setCoarse), its errors naming the option.
void setCoarse(sim::Scenario& s, double sigma) {
  try {
    histvs::setCoarse(s.method, sigma);
  } catch (const InvalidArgument& e) {
    detail::fail("Option --coarse-sigma: ", e.what());
  }
}

// Registers an option whose value edits the scenario.
template <class T>
CLI::Option* edit(CLI::App* c, const std::shared_ptr<ServoArgs>& a, const std::string& name, const std::string& help,
                  std::function<void(sim::Scenario&, const T&)> f) {
  return c->add_option_function<T>(
      name, [a, f](const T& v) { a->edits.push_back([f, v](sim::Scenario& s) { f(s, v); }); }, help);
}

CLI::Option* flag(CLI::App* c, const std::shared_ptr<ServoArgs>& a, const std::string& name, const std::string& help,
                  std::function<void(sim::Scenario&)> f) {
  return c->add_flag_callback(
      name, [a, f] { a->edits.push_back(f); }, help);
}

// Whether a stage builds its interaction matrix from a depth map (any depth
// mode but constant), which is what --desired-depth gives.
bool readsDepthMaps(const Method& m) {
  bool any = false;
  for (const Stage& st : m.stages) forEachFeature(st, [&](const auto& o) { any = any || o.depth != DepthMode::constant; });
  return any;
}

sim::Scenario configure(const ServoArgs& a) {
  sim::Scenario s = sim::scenario(a.scenario);
  if (!a.method.empty()) s.method = method(a.method);
  if (!a.method_file.empty()) s.method = sim::readMethodFile(a.method_file);
  for (const Edit& e : a.edits) e(s);
  s.robot = a.robot->resolved();
  if (a.desired_depth.empty() && (a.depth_scale_given || !a.depth_size.empty()))
    detail::fail("Options --depth-scale and --depth-size describe the --desired-depth file, and none is given.");
  if (!a.desired_depth.empty()) {
    if (!readsDepthMaps(s.method))
      detail::fail("Option --desired-depth gives the desired view's depth map, and every stage of method ",
                   s.method.name, " (", s.method.stageNames(),
                   ") uses the constant depth Z; add --depth desired (or exact) for the map to be used.");
    if (a.depth_scale_given && !(a.depth_scale > 0))
      detail::fail("Option --depth-scale must be positive (metres per stored unit), got ", a.depth_scale,
                   "; leave it out for the default (0.001 for 16-bit files, 1 for float32).");
    io::DepthMapFormat f{a.depth_scale, 0, 0};
    if (!a.depth_size.empty()) std::tie(f.width, f.height) = parseIntSize("--depth-size", a.depth_size);
    s.scene.desired_depth =
        std::make_shared<const cv::Mat>(io::readDepthMap(a.desired_depth, f, s.scene.width, s.scene.height));
  }
  s.method.validate();
  s.scene.validate();
  s.stop.validate();
  s.loop.validate();
  s.perturb.validate();
  return s;
}

nlohmann::json illuminationJson(const sim::Illumination& il) {
  nlohmann::json j = nlohmann::json::object();
  if (il.light) {
    const sim::PointLight& l = *il.light;
    j["light"] = {{"attached", sim::toString(l.attached)},
                  {"position_m", {l.position.x(), l.position.y(), l.position.z()}},
                  {"intensity", l.intensity},
                  {"ambient", l.ambient},
                  {"reference_distance_m", l.reference_distance_m}};
  }
  if (il.material) j["material"] = {{"ks", il.material->ks}, {"shininess", il.material->shininess}};
  if (il.shadow) {
    const sim::ShadowDisc& d = *il.shadow;
    j["shadow"] = {{"centre_m", {d.centre.x(), d.centre.y(), d.centre.z()}},
                   {"normal", {d.normal.x(), d.normal.y(), d.normal.z()}},
                   {"radius_m", d.radius_m},
                   {"start_iteration", d.start_iteration}};
  }
  return j;
}

nlohmann::json perturbationsJson(const sim::Perturbations& p) {
  return {{"occluder",
           {{"area_fraction", p.occluder.area_fraction},
            {"start_iteration", p.occluder.start_iteration},
            {"centre", {p.occluder.centre_x, p.occluder.centre_y}},
            {"velocity_px", {p.occluder.velocity_x_px, p.occluder.velocity_y_px}},
            {"travel_iterations", p.occluder.travel_iterations},
            {"grey", p.occluder.grey}}},
          {"lighting",
           {{"gain", p.lighting.gain},
            {"offset", p.lighting.offset},
            {"ramp", p.lighting.ramp},
            {"start_iteration", p.lighting.start_iteration}}},
          {"noise", {{"sigma", p.noise.sigma}, {"seed", p.noise.seed}}},
          {"illumination", illuminationJson(p.illumination)},
          {"blur", {{"exposure_s", p.blur.exposure_s}, {"subframes", p.blur.subframes}}}};
}

// Everything a run was set up with: scenario, scene, method, rules, offset.
nlohmann::json setupJson(const sim::Scenario& s, const std::string& texture) {
  const sim::Scene& sc = s.scene;
  nlohmann::json j;
  j["scenario"] = s.name;
  j["description"] = s.description;
  j["method"] = toJson(s.method);
  j["stop"] = toJson(s.stop);
  j["loop"] = toJson(s.loop);
  j["camera"] = {{"px", sc.camera.px}, {"py", sc.camera.py}, {"u0", sc.camera.u0}, {"v0", sc.camera.v0}};
  j["image_size"] = {sc.width, sc.height};
  if (sc.raycast_scene)
    j["scene"] = {{"raycast", sc.scene_name},
                  {"surfaces", sc.raycast_scene->description().surfaces.size()},
                  {"triangles", sc.raycast_scene->triangleCount()},
                  {"distance_m", sc.distance_m},
                  {"constant_z_m", sc.constant_z},
                  {"supersampling", sc.raycast.supersampling},
                  {"colour", sc.colour}};
  else
    j["scene"] = {{"plane_size_m", {sc.plane_width_m, sc.plane_height_m}},
                  {"texture", texture},
                  {"distance_m", sc.distance_m},
                  {"constant_z_m", sc.constant_z},
                  {"supersampling", sc.render.supersampling},
                  {"colour", sc.colour}};
  j["perturbations"] = perturbationsJson(s.perturb);
  j["robot"] = toJson(s.robot);
  j["init"] = {s.init(0), s.init(1), s.init(2), s.init(3) * 180 / M_PI, s.init(4) * 180 / M_PI, s.init(5) * 180 / M_PI};
  return j;
}

int runServoCommand(const ServoArgs& a) {
  const sim::Scenario s = configure(a);
  // Before the run, so that a dry run keeps the method it validated.
  if (!a.save_method.empty()) sim::writeMethodFile(a.save_method, s.method);
  if (a.list_options) {
    // Each option's place for --set, its value and the schema's help.
    const std::vector<OptionHelp> options = describeOptions(s.method);
    std::size_t place = 0, value = 0;
    for (const OptionHelp& o : options) place = std::max(place, o.place.size()), value = std::max(value, o.value.size());
    for (const OptionHelp& o : options)
      std::printf("%-*s  %-*s  %s\n", static_cast<int>(place), o.place.c_str(), static_cast<int>(value),
                  o.value.c_str(), o.help.c_str());
    return 0;
  }
  if (a.dry_run) {
    // Checks the folder and sets up what the run would (scene, plant, servo
    // and its desired view) without moving: it refuses what the run
    // refuses, in the same order.
    sim::checkOutputFolder("--out", a.out);
    const std::string texture = sim::checkScenario(s);
    std::printf("%s\n", setupJson(s, texture).dump(2).c_str());
    return 0;
  }
  sim::createOutputFolder("--out", a.out);
  const auto path = [&](const char* f) { return (std::filesystem::path(a.out) / f).string(); };
  const bool tty = ::isatty(STDERR_FILENO);
  auto progress = [&](const IterationRecord& r) {
    if (a.quiet) return;
    if (tty ? r.iteration % 5 == 0 : r.iteration % 100 == 0) {
      std::fprintf(stderr, "%siteration %5d  stage %d  error %.4g  pose %.3f mm %.4f deg  %.3f ms%s", tty ? "\r" : "",
                   r.iteration, r.stage + 1, r.feature_error, r.translation_error_m * 1e3, r.rotation_error_deg,
                   r.step_ms, tty ? "   " : "\n");
      std::fflush(stderr);
    }
  };
  if (!a.quiet)
    std::fprintf(stderr, "histvs servo: %s, method %s (%s), initial offset %.2f mm %.3f deg\n", s.name.c_str(),
                 s.method.name.c_str(), s.method.stageNames().c_str(), s.init.head<3>().norm() * 1e3,
                 s.init.tail<3>().norm() * 180 / M_PI);
  const sim::ScenarioRun run = sim::runScenario(s, progress);
  if (tty && !a.quiet) std::fprintf(stderr, "\n");
  const ServoSummary& summary = run.summary;

  nlohmann::json j = toJson(summary);
  j.update(setupJson(s, run.texture));
  j["servo"] = run.servo;
  j["travel_m"] = run.travel_m;
  j["reach_m"] = run.reach_m;
  // summary.json last, and an earlier run's removed first: a folder with a
  // summary.json holds that run's whole report, even after a full disk.
  if (std::error_code ec; !std::filesystem::remove(path("summary.json"), ec) && ec)
    throw sim::ResourceError("Cannot remove the earlier run's '" + path("summary.json") + "': " + ec.message() + ".");
  sim::writeFileAtomic(path("trajectory.csv"), trajectoryCsv(summary));
  sim::writeImageAtomic(path("desired.png"), run.desired);
  sim::writeImageAtomic(path("initial.png"), run.initial);
  sim::writeImageAtomic(path("final.png"), run.final_image);
  sim::writeImageAtomic(path("diff_initial.png"), differenceImage(run.initial, run.desired));
  sim::writeImageAtomic(path("diff_final.png"), differenceImage(run.final_image, run.desired));
  sim::writeFileAtomic(path("summary.json"), j.dump(2) + "\n");
  std::printf("%s: %s (report in %s)\n", s.name.c_str(), summary.briefReport().c_str(), a.out.c_str());
  if (!a.quiet) std::fprintf(stderr, "%s\n", summary.message.c_str());
  return summary.success ? 0 : 1;
}

void addMethodOptions(CLI::App* c, const std::shared_ptr<ServoArgs>& a) {
  using S = sim::Scenario;
  edit<std::string>(c, a, "--feature", "Keep only the stages of this kind: " + choices<StageKind>(),
                    [](S& s, const std::string& v) { keepOnly(s.method, parse<StageKind>(v)); });
  edit<std::string>(c, a, "--finish", "Finishing stage after the histogram stages: none | photometric | zncc",
                    [](S& s, const std::string& v) { setFinish(s, v); });
  edit<double>(c, a, "--coarse-sigma",
               "Coarse-to-fine: a first histogram stage on images Gaussian-filtered with this sigma (px; 0: none)",
               [](S& s, const double& v) { setCoarse(s, v); });
  edit<double>(c, a, "--switch-translation", "Switch threshold on |v|/Z (1/s)",
               [](S& s, const double& v) { s.method.switch_rule.translation = v; });
  edit<double>(c, a, "--switch-rotation", "Switch threshold on |w| (rad/s)",
               [](S& s, const double& v) { s.method.switch_rule.rotation = v; });
  edit<int>(c, a, "--switch-patience", "Consecutive slow iterations before the switch",
            [](S& s, const int& v) { s.method.switch_rule.patience = v; });
  edit<std::string>(c, a, "--grid", "Windows: G or GXxGY (1..16 each)", [](S& s, const std::string& v) {
    const auto n = parseIntSize("--grid", v.find('x') == std::string::npos ? v + "x" + v : v);
    forGrids(s, "--grid", [&](HistogramGridOptions& g) { std::tie(g.grid_x, g.grid_y) = n; });
  });
  edit<int>(c, a, "--bins", "Histogram bins Nc (2..256), of grey levels and of each colour plane",
            [](S& s, const int& v) { forGrids(s, "--bins", [&](HistogramGridOptions& g) { g.bins = v; }); });
  edit<std::string>(c, a, "--window", choices<WindowShape>(), [](S& s, const std::string& v) {
    const WindowShape w = parse<WindowShape>(v);
    forGrids(s, "--window", [&](HistogramGridOptions& g) { g.window = w; });
  });
  edit<double>(c, a, "--gaussian-sigma", "Gaussian window sigma, fraction of the cell size", [](S& s, const double& v) {
    forGrids(s, "--gaussian-sigma", [&](HistogramGridOptions& g) { g.gaussian_sigma = v; });
  });
  edit<double>(c, a, "--sqrt-epsilon", "Regularisation of sqrt(p + eps) in the Matusita distance",
               [](S& s, const double& v) {
                 forGrids(s, "--sqrt-epsilon", [&](HistogramGridOptions& g) { g.sqrt_epsilon = v; });
               });
  edit<std::string>(c, a, "--jacobian", "spline (the paper) | kernel (docs/derivation.md [kernel-form])",
                    [](S& s, const std::string& v) {
                      const JacobianForm f = parse<JacobianForm>(v);
                      forGrids(s, "--jacobian", [&](HistogramGridOptions& g) { g.jacobian = f; });
                    });
  edit<std::string>(c, a, "--combine",
                    "The first stage becomes one stage stacking these kinds (comma-separated, two or more, each "
                    "with that stage's options): e.g. histogram,orientation",
                    [](S& s, const std::string& v) {
                      std::vector<StageKind> kinds;
                      std::stringstream list(v);
                      for (std::string k; std::getline(list, k, ',');) kinds.push_back(parse<StageKind>(k));
                      combineFirst(s.method, kinds);
                    });
  edit<std::string>(c, a, "--weighting",
                    "How a combined stage weighs its features: " + choices<FeatureWeighting>() +
                        " (docs/derivation.md [combined-stage])",
                    [](S& s, const std::string& v) {
                      const FeatureWeighting w = parse<FeatureWeighting>(v);
                      forFeatures<CombinedServoOptions>(s, "--weighting", [&](CombinedServoOptions& c) { c.weighting = w; });
                    });
  edit<std::string>(c, a, "--colour-space", "Planes of the colour stages: " + choices<ColourSpace>(),
                    [](S& s, const std::string& v) {
                      const ColourSpace space = parse<ColourSpace>(v);
                      forFeatures<ColourServoOptions>(s, "--colour-space", [&](ColourServoOptions& c) { c.space = space; });
                    });
  edit<std::string>(c, a, "--law", "Histogram law: rho (the paper) | bins (bin residuals)",
                    [](S& s, const std::string& v) {
                      const HistogramLaw l = parse<HistogramLaw>(v);
                      forFeatures<HistogramServoOptions>(s, "--law", [&](HistogramServoOptions& h) { h.law = l; });
                    });
  edit<std::string>(c, a, "--zncc-tiles", "ZNCC tiles: G or GXxGY (1..32 each)", [](S& s, const std::string& v) {
    const auto n = parseIntSize("--zncc-tiles", v.find('x') == std::string::npos ? v + "x" + v : v);
    forFeatures<ZnccServoOptions>(s, "--zncc-tiles", [&](ZnccServoOptions& z) { std::tie(z.tiles_x, z.tiles_y) = n; });
  });
  edit<std::string>(
      c, a, "--orientation-grid", "Orientation windows: G or GXxGY (1..16 each)", [](S& s, const std::string& v) {
        const auto n = parseIntSize("--orientation-grid", v.find('x') == std::string::npos ? v + "x" + v : v);
        forFeatures<OrientationServoOptions>(s, "--orientation-grid",
                                             [&](OrientationServoOptions& o) { std::tie(o.grid_x, o.grid_y) = n; });
      });
  edit<int>(c, a, "--orientation-bins", "Orientation bins over the circle (4..64)", [](S& s, const int& v) {
    forFeatures<OrientationServoOptions>(s, "--orientation-bins", [&](OrientationServoOptions& o) { o.bins = v; });
  });
  edit<int>(c, a, "--mi-bins", "MI bins Nc (2..64; the histograms carry Nc + 2)",
            [](S& s, const int& v) { forMi(s, "--mi-bins", [&](MutualInformationOptions& m) { m.bins = v; }); });
  edit<int>(c, a, "--mi-spline-order", "MI B-spline order: 3 (quadratic) | 4 (cubic)", [](S& s, const int& v) {
    forMi(s, "--mi-spline-order", [&](MutualInformationOptions& m) { m.spline_order = v; });
  });
  edit<std::string>(c, a, "--mi-hessian", "Where the MI Hessian is taken: " + choices<MiHessian>(),
                    [](S& s, const std::string& v) {
                      const MiHessian h = parse<MiHessian>(v);
                      forMi(s, "--mi-hessian", [&](MutualInformationOptions& m) { m.hessian = h; });
                    });
  edit<std::string>(c, a, "--mi-hessian-form", "First-order part of the MI Hessian: " + choices<MiHessianForm>(),
                    [](S& s, const std::string& v) {
                      const MiHessianForm h = parse<MiHessianForm>(v);
                      forMi(s, "--mi-hessian-form", [&](MutualInformationOptions& m) { m.hessian_form = h; });
                    });
  edit<std::string>(c, a, "--mi-jacobian",
                    "MI gradient: spline (the paper) | kernel (docs/derivation.md [mi-kernel-form])",
                    [](S& s, const std::string& v) {
                      const JacobianForm f = parse<JacobianForm>(v);
                      forMi(s, "--mi-jacobian", [&](MutualInformationOptions& m) { m.jacobian = f; });
                    });
  edit<std::string>(c, a, "--mi-grid", "MI windows: G or GXxGY (1..16 each; 1: one MI over the image)",
                    [](S& s, const std::string& v) {
                      const auto n = parseIntSize("--mi-grid", v.find('x') == std::string::npos ? v + "x" + v : v);
                      forMi(s, "--mi-grid", [&](MutualInformationOptions& m) { std::tie(m.grid_x, m.grid_y) = n; });
                    });
  edit<std::string>(c, a, "--mi-window", "MI window shape: " + choices<WindowShape>(), [](S& s, const std::string& v) {
    const WindowShape w = parse<WindowShape>(v);
    forMi(s, "--mi-window", [&](MutualInformationOptions& m) { m.window = w; });
  });
  // The options below set every stage that has them.
  edit<std::string>(c, a, "--gradient", choices<GradientFilter>(), [](S& s, const std::string& v) {
    setGradient(s.method, parse<GradientFilter>(v));
  });
  edit<int>(c, a, "--border", "Pixels left out on each side", [](S& s, const int& v) {
    setBorder(s.method, v);
  });
  edit<std::string>(c, a, "--interaction", "current | desired", [](S& s, const std::string& v) {
    if (v != "current" && v != "desired")
      detail::fail("Option --interaction must be current or desired, got '", v, "'.");
    setInteraction(s.method, v == "desired");
  });
  edit<std::string>(c, a, "--depth",
                    "constant (the paper) | exact (the current view's depth map) | desired (the desired view's map)",
                    [](S& s, const std::string& v) { setDepthMode(s.method, parse<DepthMode>(v)); });
  edit<int>(c, a, "--depth-edge-radius",
            "Occlusion-edge rule radius of the depth-map modes (docs/derivation.md [edge-owner-rule]; default 1, "
            "and 6 for the desired map with current images; 0: off)",
            [](S& s, const int& v) { setDepthEdgeRadius(s.method, v); });
  edit<int>(c, a, "--threads", "Threads for the feature passes (results identical for any count)",
            [](S& s, const int& v) { setThreads(s.method, v); });
  edit<std::string>(
      c, a, "--impl", "Kernels: simd (vectorised) | scalar (the double reference)",
      [](S& s, const std::string& v) { setImplementation(s.method, parse<Implementation>(v)); });
  flag(c, a, "--robust",
       "Robust weights: histogram windows (bins law), orientation windows, ZNCC tiles and photometric pixels "
       "spoilt by an occluder or a local lighting change lose their say",
       [](S& s) { setRobust(s.method, true); });
  flag(c, a, "--normalize",
       "Intensity normalisation of both images for every stage (5th/95th percentiles to 32/224): undoes a global "
       "change of exposure",
       [](S& s) {
         for (Stage& st : s.method.stages) st.preprocessing.normalize = true;
       });
  flag(c, a, "--track-light",
       "Light tracking on every normalised stage: a change of light during the run is fitted frame to frame on a grid "
       "of cells and undone before the normalisation, whose percentiles stay those of the stage's first frame "
       "(docs/derivation.md [light-tracking])",
       [](S& s) {
         bool any = false;
         for (Stage& st : s.method.stages)
           if (st.preprocessing.normalize) any = st.preprocessing.track_light = true;
         if (!any)
           detail::fail("--track-light tracks the light before the intensity normalisation, and no stage of ",
                        s.method.name, " is normalised; give --normalize before it.");
       });
  edit<std::string>(c, a, "--control", choices<ControlLaw>() + " (every stage)", [](S& s, const std::string& v) {
    const ControlLaw law = parse<ControlLaw>(v);
    editLaws(s.method, [&](ControlOptions& c) { c.law = law; });
  });
  edit<double>(c, a, "--lambda", "Gain lambda of every stage (1/s; docs/derivation.md [delay-stability])",
               [](S& s, const double& v) { editLaws(s.method, [&](ControlOptions& c) { c.lambda = v; }); });
  edit<double>(c, a, "--mu", "LM damping mu of every stage (replaces the method's mu schedule)",
               [](S& s, const double& v) {
                 editLaws(s.method, [&](ControlOptions& c) {
                   c.mu = v;
                   c.mu_switch_iteration = -1;
                 });
               });
  flag(c, a, "--adaptive-mu",
       "LM damping that falls while the feature error falls and rises when it rises (--mu is the start)",
       [](S& s) { editLaws(s.method, [](ControlOptions& c) { c.adaptive_mu = true; }); });
  c->add_option_function<std::vector<std::string>>(
      "--set",
      [a](const std::vector<std::string>& v) {
        a->edits.push_back([v](S& s) { s.method = withOptions("--set", s.method, v); });
      },
      kSetHelp);
}

void addRuleOptions(CLI::App* c, const std::shared_ptr<ServoArgs>& a) {
  using S = sim::Scenario;
  edit<int>(c, a, "--max-iterations", "Iteration limit", [](S& s, const int& v) { s.stop.max_iterations = v; });
  edit<double>(c, a, "--stop-velocity", "Converged when |v| stays below this (0: never)",
               [](S& s, const double& v) { s.stop.velocity = v; });
  edit<double>(c, a, "--stop-error", "Converged when the feature error falls to this (0: never)",
               [](S& s, const double& v) { s.stop.feature_error = v; });
  edit<double>(c, a, "--lost-untextured",
               "Scene lost when the untextured fraction of the image exceeds the desired view's by this (0: never)",
               [](S& s, const double& v) { s.stop.lost_untextured = v; });
  edit<int>(c, a, "--lost-rising", "Scene lost when the feature error rises this many iterations in a row (0: never)",
            [](S& s, const int& v) { s.stop.lost_rising_iterations = v; });
  edit<double>(c, a, "--workspace-radius",
               "Metres (0: none): hold the camera within this of where it started, sliding it along the sphere; "
               "held there without progress the run ends as workspace-limit (docs/derivation.md [workspace-hold])",
               [](S& s, const double& v) { s.stop.workspace_radius = v; });
  edit<int>(c, a, "--roll-search",
            "Times a stall of the last stage may roll the camera by the turn of the view that matches better, and "
            "start again (0: never; docs/derivation.md [roll-search])",
            [](S& s, const int& v) { s.stop.roll_search.tries = v; });
  edit<int>(c, a, "--oscillation-window",
            "Steps over which an oscillating velocity is recognised (0: never; docs/derivation.md [oscillation-rule])",
            [](S& s, const int& v) { s.stop.oscillation.window = v; });
  edit<int>(c, a, "--max-gain-reductions",
            "Times the servo may halve its gain when the velocity oscillates (0: it only reports the oscillation)",
            [](S& s, const int& v) { s.stop.oscillation.max_reductions = v; });
  edit<double>(c, a, "--dt", "Sampling time (s), at most 10", [](S& s, const double& v) {
    // Beyond a loop's period, where one step's motion v dt can leave every
    // bound (1e300 s makes the first pose infinite).
    if (!(v > 0 && v <= 10)) detail::fail("Option --dt must be in (0, 10] seconds, got ", v, ".");
    s.loop.dt = v;
  });
}

void addSceneOptions(CLI::App* c, const std::shared_ptr<ServoArgs>& a) {
  using S = sim::Scenario;
  edit<std::string>(c, a, "--scene",
                    "A YAML scene for the ray caster (docs/scene-format.md) in place of the textured plane; the "
                    "desired camera looks at its origin along +z from --distance",
                    [](S& s, const std::string& v) {
                      s.scene.raycast_scene = std::make_shared<const sim::RaycastScene>(sim::loadSceneFile(v));
                      s.scene.scene_name = v;
                    });
  auto planar = [](S& s, const char* option) {
    if (s.scene.raycast_scene)
      detail::fail("Option ", option, " shapes the planar scene; a ray-cast scene (", s.scene.scene_name,
                   ") names its own surfaces and textures.");
  };
  flag(c, a, "--colour",
       "A colour camera: the scene renders R, G and B (--texture read in colour; by default the colour Klimt, "
       "Klimt.ppm), the grey image is their luma, and the colour stages read the planes",
       [](S& s) { s.scene.colour = true; });
  edit<std::string>(c, a, "--texture", "Texture image file, grey or colour (default: Klimt from visp-images-data)",
                    [planar](S& s, const std::string& v) {
                      planar(s, "--texture");
                      s.scene.texture_path = v;
                    });
  edit<std::string>(c, a, "--plane-size", "Plane size WxH in metres", [planar](S& s, const std::string& v) {
    planar(s, "--plane-size");
    std::tie(s.scene.plane_width_m, s.scene.plane_height_m) = parseRealSize("--plane-size", v);
  });
  edit<double>(c, a, "--distance", "Desired camera to scene distance (m)", [](S& s, const double& v) {
    if (!(v > 0)) detail::fail("Option --distance must be positive, got ", v, ".");
    // The paper's constant depth follows the desired distance unless --z says otherwise.
    if (s.scene.constant_z == s.scene.distance_m) s.scene.constant_z = v;
    s.scene.distance_m = v;
  });
  edit<double>(c, a, "--z", "Constant depth Z in metres (default: the desired distance)",
               [](S& s, const double& v) { s.scene.constant_z = v; });
  edit<std::string>(c, a, "--camera", "Intrinsics px,py,u0,v0",
                    [](S& s, const std::string& v) { s.scene.camera = parseCamera("--camera", v); });
  edit<std::string>(c, a, "--image-size", "Image size WxH in pixels", [](S& s, const std::string& v) {
    std::tie(s.scene.width, s.scene.height) = parseImageSize("--image-size", v);
  });
  c->add_option("--desired-depth", a->desired_depth,
                "Measured depth map of the desired view: 16-bit PNG/TIFF or raw float32 (.raw, .f32, .bin)");
  c->add_option_function<double>(
      "--depth-scale",
      [a](const double& v) {
        a->depth_scale = v;
        a->depth_scale_given = true;
      },
      "Metres per depth unit (default 0.001 for 16-bit, 1 for float32)");
  c->add_option("--depth-size", a->depth_size, "Size WxH of a raw float32 depth map (default: the image size)");
  edit<int>(c, a, "--supersampling", "k x k samples per pixel in the renderer",
            [](S& s, const int& v) { s.scene.render.supersampling = s.scene.raycast.supersampling = v; });
  edit<std::string>(c, a, "--init", "Initial camera in the desired frame: tx,ty,tz,rx,ry,rz (m, deg)",
                    [](S& s, const std::string& v) { s.init = parsePose("--init", v); });
}

// --light: ring, world:x,y,z or none.
void setLight(sim::Illumination& il, const std::string& v) {
  if (v == "none") {
    il = sim::Illumination{};
    return;
  }
  sim::PointLight l = il.light.value_or(sim::PointLight{});
  if (v == "ring") {
    l.attached = sim::LightAttachment::camera;
    l.position = Eigen::Vector3d::Zero();
  } else if (v.rfind("world:", 0) == 0) {
    l.attached = sim::LightAttachment::world;
    l.position = parsePoint("--light", v.substr(6));
  } else {
    detail::fail("Option --light expects ring, world:x,y,z or none, got '", v, "'.");
  }
  il.light = l;
}

void addPerturbationOptions(CLI::App* c, const std::shared_ptr<ServoArgs>& a) {
  using S = sim::Scenario;
  edit<std::string>(c, a, "--condition",
                    "A study condition or combination (occlusion+lighting; histvs study compare --help lists them) in "
                    "place of the scenario's perturbations; the options below, given after it, adjust it",
                    [](S& s, const std::string& v) { sim::applyCondition(s, v); });
  edit<double>(c, a, "--occlusion", "Occluder covering this fraction of the image (0..1)",
               [](S& s, const double& v) { s.perturb.occluder.area_fraction = v; });
  edit<int>(c, a, "--occlusion-start", "Iteration at which the occluder appears",
            [](S& s, const int& v) { s.perturb.occluder.start_iteration = v; });
  edit<std::string>(
      c, a, "--occlusion-centre", "Its centre x,y as fractions of the image size", [](S& s, const std::string& v) {
        std::tie(s.perturb.occluder.centre_x, s.perturb.occluder.centre_y) = parseRealPair("--occlusion-centre", v);
      });
  edit<std::string>(c, a, "--occlusion-velocity", "Its motion vx,vy in pixels per iteration",
                    [](S& s, const std::string& v) {
                      std::tie(s.perturb.occluder.velocity_x_px, s.perturb.occluder.velocity_y_px) =
                          parseRealPair("--occlusion-velocity", v);
                    });
  edit<int>(c, a, "--occlusion-travel", "Iterations it moves for, then stays",
            [](S& s, const int& v) { s.perturb.occluder.travel_iterations = v; });
  edit<int>(c, a, "--occlusion-grey", "Uniform grey level of its face (-1: textured)",
            [](S& s, const int& v) { s.perturb.occluder.grey = v; });
  edit<double>(c, a, "--light-gain", "Lighting change: I' = gain I + offset + ramp (u/(W-1) - 1/2)",
               [](S& s, const double& v) { s.perturb.lighting.gain = v; });
  edit<double>(c, a, "--light-offset", "Lighting offset (grey levels)",
               [](S& s, const double& v) { s.perturb.lighting.offset = v; });
  edit<double>(c, a, "--light-ramp", "Lighting gradient across the image width (grey levels)",
               [](S& s, const double& v) { s.perturb.lighting.ramp = v; });
  edit<int>(c, a, "--light-start", "Iteration at which the lighting changes",
            [](S& s, const int& v) { s.perturb.lighting.start_iteration = v; });
  edit<double>(c, a, "--noise", "Gaussian sensor noise, sigma in grey levels",
               [](S& s, const double& v) { s.perturb.noise.sigma = v; });
  edit<unsigned long long>(c, a, "--noise-seed", "Seed of the noise",
                           [](S& s, const unsigned long long& v) { s.perturb.noise.seed = v; });
  edit<std::string>(c, a, "--light",
                    "A point light that lights the desired and current images (docs/lighting.md): ring (at the "
                    "camera centre), world:x,y,z (fixed in the scene's frame, metres) or none; it keeps the "
                    "--specular material",
                    [](S& s, const std::string& v) { setLight(s.perturb.illumination, v); });
  auto lit = [](S& s, const char* option) -> sim::PointLight& {
    if (!s.perturb.illumination.light)
      detail::fail("Option ", option, " adjusts the point light, and none is set; give --light or --condition first.");
    return *s.perturb.illumination.light;
  };
  edit<double>(c, a, "--light-ambient", "The point light's ambient part, 0..1 (default 0.3)",
               [lit](S& s, const double& v) { lit(s, "--light-ambient").ambient = v; });
  edit<double>(c, a, "--light-intensity",
               "The point light's irradiance at its reference distance (by default the desired distance), "
               "relative to the unlit albedo (default 1)",
               [lit](S& s, const double& v) { lit(s, "--light-intensity").intensity = v; });
  edit<std::string>(c, a, "--specular", "A glossy material ks,shininess (Blinn-Phong; ks in [0, 1]) under the point light",
                    [lit](S& s, const std::string& v) {
                      lit(s, "--specular");
                      const auto [ks, n] = parseRealPair("--specular", v);
                      s.perturb.illumination.material = sim::Material{ks, n};
                    });
  edit<double>(c, a, "--exposure-time",
               "Motion blur: the shutter's open time in seconds; each frame averages --blur-subframes renders "
               "along the camera's motion (0: sharp)",
               [](S& s, const double& v) { s.perturb.blur.exposure_s = v; });
  edit<int>(c, a, "--blur-subframes", "Renders averaged per blurred frame, 1..64 (default 8)",
            [](S& s, const int& v) { s.perturb.blur.subframes = v; });
}

}  // namespace

void addServoCommand(CLI::App& root, Run& run) {
  auto args = std::make_shared<ServoArgs>();
  CLI::App* c = root.add_subcommand("servo", "Run one closed-loop servo and write its report");
  c->add_option("--scenario", args->scenario, "Preset: " + join(sim::scenarioNames(), ", "))->capture_default_str();
  c->add_option("--out", args->out, "Output folder for the report")->capture_default_str();
  c->add_option(
      "--method", args->method,
      "A whole method in place of the preset's: " + join(methodNames(), " | ") + "; the options below refine it");
  c->add_option("--method-file", args->method_file,
                "A method saved as JSON or YAML (.yaml, .yml) in place of the preset's (a run's summary.json, the "
                "--dry-run output, --save-method's file, or Method.to_json(); docs/usage.md); the options below refine "
                "it")
      ->excludes("--method");
  addMethodOptions(c, args);
  addRuleOptions(c, args);
  addSceneOptions(c, args);
  addPerturbationOptions(c, args);
  addRobotOptions(c, args->robot);
  c->add_flag("--quiet", args->quiet, "No progress line");
  c->add_flag("--dry-run", args->dry_run, "Validate the options, print the resolved set-up as JSON, do not run");
  c->add_flag("--list-options", args->list_options,
              "Print every option of the method, with the edits above applied: its place for --set, its value and "
              "what it does; do not run")
      ->excludes("--dry-run");
  c->add_option("--save-method", args->save_method,
                "Write the method, with every option above applied, to this file (JSON, or YAML for .yaml and .yml) "
                "before the run, for --method-file to read back (docs/usage.md)");
  c->footer("Methods:\n" + describeMethods());
  c->callback([&run, args] { run = [args] { return runServoCommand(*args); }; });
}

}  // namespace histvs::cli
