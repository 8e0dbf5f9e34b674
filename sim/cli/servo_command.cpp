// histvs servo: one closed-loop run on a preset, with every option of the
// feature, the law and the scene overridable, writing its report.
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <memory>
#include <opencv2/core.hpp>

#include "commands.hpp"
#include "histvs/error.hpp"
#include "histvs_sim/atomic_file.hpp"
#include "histvs_sim/depth_map_io.hpp"
#include "histvs_sim/raycast/scene_loader.hpp"
#include "histvs_sim/scenario.hpp"
#include "histvs_sim/compare_study.hpp"
#include "histvs_sim/scenario_run.hpp"
#include "parse.hpp"
#include "report.hpp"

namespace histvs::cli {

namespace {

struct ServoArgs {
  std::string scenario = "paper-6dof";
  std::string out = "out/servo";
  std::string method, impl, feature, finish, window, jacobian, gradient, law, interaction, depth, control;
  std::string grid, init, texture, plane_size, camera, image_size, scene;
  std::string desired_depth, depth_size;  // a measured desired depth map (depth_map_io.hpp)
  double depth_scale = 0;
  int depth_edge_radius = -1;
  int switch_patience = 0, bins = 0, border = -1, max_iterations = 0, supersampling = 0, threads = 0;
  double switch_translation = -1, switch_rotation = -1, gaussian_sigma = 0, sqrt_epsilon = 0, lambda = 0, mu = -1, distance = 0, z = 0, dt = 0, stop_velocity = -1, stop_error = -1;
  bool quiet = false;
  bool adaptive_mu = false;
  bool dry_run = false;
  bool robust = false;
  bool normalize = false;
  double occlusion = -1, light_gain = 0, light_offset = 0, light_ramp = 0, noise = -1, coarse_sigma = -1;
  int occlusion_start = -1, occlusion_travel = -1, occlusion_grey = -2, light_start = -1;
  std::string occlusion_centre, occlusion_velocity;
  long long noise_seed = -1;
};


template <class E>
E pick(const std::string& option, const std::string& text, const std::map<std::string, E>& choices) {
  auto it = choices.find(text);
  if (it == choices.end()) {
    std::string known;
    for (const auto& [k, v] : choices) known += (known.empty() ? "" : ", ") + k;
    detail::fail("Option ", option, " must be one of ", known, "; got '", text, "'.");
  }
  return it->second;
}

// Applies the overrides given on the command line to the preset.
sim::Scenario configure(const ServoArgs& a) {
  sim::Scenario s = sim::scenario(a.scenario);
  if (!a.method.empty()) s = sim::applyMethod(s, a.method);
  HistogramGridOptions& g = s.histogram.grid;
  if (!a.feature.empty())
    s.feature = pick<sim::FeatureKind>("--feature", a.feature,
                                       {{"histogram", sim::FeatureKind::histogram},
                                        {"photometric", sim::FeatureKind::photometric}});
  if (!a.finish.empty())
    s.finish = pick<sim::FinishKind>("--finish", a.finish,
                                     {{"none", sim::FinishKind::none}, {"photometric", sim::FinishKind::photometric}});
  if (a.switch_translation >= 0) s.switch_rule.translation = a.switch_translation;
  if (a.switch_rotation >= 0) s.switch_rule.rotation = a.switch_rotation;
  if (a.switch_patience) s.switch_rule.patience = a.switch_patience;
  if (!a.grid.empty()) {
    if (a.grid.find('x') == std::string::npos) {
      const auto n = parseIntSize("--grid", a.grid + "x" + a.grid);
      g.grid_x = n.first;
      g.grid_y = n.second;
    } else {
      const auto n = parseIntSize("--grid", a.grid);
      g.grid_x = n.first;
      g.grid_y = n.second;
    }
  }
  if (a.bins) g.bins = a.bins;
  if (!a.window.empty())
    g.window = pick<WindowShape>("--window", a.window,
                                 {{"cell", WindowShape::cell}, {"gaussian", WindowShape::gaussian}, {"cos2", WindowShape::cos2}});
  if (a.gaussian_sigma) g.gaussian_sigma = a.gaussian_sigma;
  if (a.sqrt_epsilon) g.sqrt_epsilon = a.sqrt_epsilon;
  if (!a.jacobian.empty())
    g.jacobian = pick<JacobianForm>("--jacobian", a.jacobian, {{"spline", JacobianForm::spline}, {"kernel", JacobianForm::kernel}});
  if (!a.gradient.empty()) {
    const auto f = pick<GradientFilter>(
        "--gradient", a.gradient,
        {{"central", GradientFilter::central}, {"sobel", GradientFilter::sobel}, {"visp7", GradientFilter::visp7}});
    g.gradient = f;
    s.photometric.photometric.gradient = f;
  }
  if (a.border >= 0) {
    g.border = a.border;
    s.photometric.photometric.border = a.border;
  }
  if (a.threads) {
    g.threads = a.threads;
    s.photometric.photometric.threads = a.threads;
  }
  if (!a.impl.empty()) {
    const auto i = pick<Implementation>("--impl", a.impl, {{"scalar", Implementation::scalar}, {"simd", Implementation::simd}});
    g.implementation = i;
    s.photometric.photometric.implementation = i;
  }
  if (!a.law.empty()) s.histogram.law = pick<HistogramLaw>("--law", a.law, {{"rho", HistogramLaw::rho}, {"bins", HistogramLaw::bins}});
  if (!a.interaction.empty()) {
    const bool at_desired = pick<bool>("--interaction", a.interaction, {{"current", false}, {"desired", true}});
    s.histogram.interaction_at_desired = at_desired;
    s.photometric.photometric.interaction_at_desired = at_desired;
  }
  if (!a.depth.empty()) {
    const DepthMode mode = pick<DepthMode>(
        "--depth", a.depth,
        {{"constant", DepthMode::constant}, {"exact", DepthMode::exact}, {"desired", DepthMode::desired}});
    s.histogram.depth = mode;
    s.photometric.depth = mode;
  }
  if (!a.control.empty())
    s.servo.control.law = pick<ControlLaw>("--control", a.control,
                                           {{"gn", ControlLaw::gauss_newton}, {"lm", ControlLaw::levenberg_marquardt}});
  if (a.lambda) s.servo.control.lambda = a.lambda;
  if (a.mu >= 0) {
    s.servo.control.mu = a.mu;
    s.servo.control.mu_switch_iteration = -1;
  }
  if (a.adaptive_mu) s.servo.control.adaptive_mu = true;
  if (a.robust) s.histogram.robust = s.photometric.robust = true;
  if (a.normalize) s.normalize_intensity = true;
  if (a.max_iterations) s.servo.max_iterations = a.max_iterations;
  if (a.dt) s.servo.dt = a.dt;
  if (a.stop_velocity >= 0) s.servo.stop_velocity = a.stop_velocity;
  if (a.stop_error >= 0) s.servo.stop_feature_error = a.stop_error;
  if (a.supersampling) s.render.supersampling = s.raycast.supersampling = a.supersampling;
  if (!a.scene.empty()) {
    s.raycast_scene = std::make_shared<const sim::RaycastScene>(sim::loadSceneFile(a.scene));
    s.scene_name = a.scene;
  }
  if (s.raycast_scene && !(a.texture.empty() && a.plane_size.empty()))
    detail::fail("Options --texture and --plane-size shape the planar scene; a ray-cast scene (", s.scene_name,
                 ") names its own surfaces and textures.");
  if (!a.init.empty()) s.init = parsePose("--init", a.init);
  sim::Perturbations& p = s.perturb;
  if (a.occlusion >= 0) p.occluder.area_fraction = a.occlusion;
  if (a.occlusion_start >= 0) p.occluder.start_iteration = a.occlusion_start;
  if (a.occlusion_travel >= 0) p.occluder.travel_iterations = a.occlusion_travel;
  if (a.occlusion_grey != -2) p.occluder.grey = a.occlusion_grey;
  if (!a.occlusion_centre.empty())
    std::tie(p.occluder.centre_x, p.occluder.centre_y) = parseRealPair("--occlusion-centre", a.occlusion_centre);
  if (!a.occlusion_velocity.empty())
    std::tie(p.occluder.velocity_x_px, p.occluder.velocity_y_px) = parseRealPair("--occlusion-velocity", a.occlusion_velocity);
  if (a.light_gain) p.lighting.gain = a.light_gain;
  if (a.light_offset) p.lighting.offset = a.light_offset;
  if (a.light_ramp) p.lighting.ramp = a.light_ramp;
  if (a.light_start >= 0) p.lighting.start_iteration = a.light_start;
  if (a.noise >= 0) p.noise.sigma = a.noise;
  if (a.noise_seed >= 0) p.noise.seed = static_cast<unsigned long long>(a.noise_seed);
  p.validate();
  if (a.coarse_sigma >= 0) s.coarse_sigma = a.coarse_sigma;
  if (s.coarse_sigma > 0 && s.feature != sim::FeatureKind::histogram)
    detail::fail("Option --coarse-sigma prefilters the histogram stage; the feature is ", sim::toString(s.feature), ".");
  if (!a.texture.empty()) s.texture_path = a.texture;
  if (!a.plane_size.empty()) std::tie(s.plane_width_m, s.plane_height_m) = parseRealSize("--plane-size", a.plane_size);
  if (a.distance) {
    if (!(a.distance > 0)) detail::fail("Option --distance must be positive, got ", a.distance, ".");
    // The paper's constant depth follows the desired distance unless --z says otherwise.
    if (s.constant_z == s.distance_m) s.constant_z = a.distance;
    s.distance_m = a.distance;
  }
  if (a.z) s.constant_z = a.z;
  if (!a.camera.empty()) s.camera = parseCamera("--camera", a.camera);
  if (!a.image_size.empty()) std::tie(s.width, s.height) = parseIntSize("--image-size", a.image_size);
  if (a.depth_edge_radius >= 0)
    for (DepthEdgeOptions* e : {&s.histogram.depth_edges, &s.photometric.depth_edges})
      e->edge_radius = e->desired_edge_radius = a.depth_edge_radius;
  if (!a.desired_depth.empty()) {
    sim::DepthMapFormat f{a.depth_scale, 0, 0};
    if (!a.depth_size.empty()) std::tie(f.width, f.height) = parseIntSize("--depth-size", a.depth_size);
    s.desired_depth = std::make_shared<const cv::Mat>(sim::loadDepthMap(a.desired_depth, f, s.width, s.height));
  }
  s.histogram.validate();
  s.switch_rule.validate();
  s.servo.validate();
  s.render.validate();
  s.raycast.validate();
  return s;
}

nlohmann::json controlJson(const ServoOptions& o) {
  return {{"law", toString(o.control.law)},
          {"lambda", o.control.lambda},
          {"mu", o.control.mu},
          {"mu_switch_iteration", o.control.mu_switch_iteration},
          {"mu_final", o.control.mu_final},
          {"dt", o.dt},
          {"max_iterations", o.max_iterations},
          {"stop_velocity", o.stop_velocity},
          {"stop_patience", o.stop_patience}};
}

// Everything a run was set up with: scenario, feature, law, camera, scene, offset.
nlohmann::json setupJson(const sim::Scenario& s, const nlohmann::json& feature, const std::string& texture) {
  nlohmann::json j;
  j["scenario"] = s.name;
  j["description"] = s.description;
  j["feature"] = feature;
  j["control"] = controlJson(s.servo);
  j["camera"] = {{"px", s.camera.px}, {"py", s.camera.py}, {"u0", s.camera.u0}, {"v0", s.camera.v0}};
  j["image_size"] = {s.width, s.height};
  if (s.raycast_scene)
    j["scene"] = {{"raycast", s.scene_name},
                  {"surfaces", s.raycast_scene->description().surfaces.size()},
                  {"triangles", s.raycast_scene->triangleCount()},
                  {"distance_m", s.distance_m},
                  {"constant_z_m", s.constant_z},
                  {"supersampling", s.raycast.supersampling}};
  else
    j["scene"] = {{"plane_size_m", {s.plane_width_m, s.plane_height_m}},
                  {"texture", texture},
                  {"distance_m", s.distance_m},
                  {"constant_z_m", s.constant_z},
                  {"supersampling", s.render.supersampling}};
  const sim::Perturbations& p = s.perturb;
  j["perturbations"] = {{"occluder",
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
                        {"noise", {{"sigma", p.noise.sigma}, {"seed", p.noise.seed}}}};
  j["coarse_sigma_px"] = s.coarse_sigma;
  j["normalize_intensity"] = s.normalize_intensity;
  j["init"] = {s.init(0), s.init(1), s.init(2), s.init(3) * 180 / M_PI, s.init(4) * 180 / M_PI, s.init(5) * 180 / M_PI};
  return j;
}

int runServoCommand(const ServoArgs& a) {
  const sim::Scenario s = configure(a);
  if (a.dry_run) {
    // Builds what the run would (scene, renderer, feature) without running it.
    std::string texture;
    (void)sim::makeRenderer(s, texture);
    std::printf("%s\n", setupJson(s, sim::makeFeature(s)->describe(), texture).dump(2).c_str());
    return 0;
  }
  std::filesystem::create_directories(a.out);
  const auto path = [&](const char* f) { return (std::filesystem::path(a.out) / f).string(); };
  const bool tty = ::isatty(STDERR_FILENO);
  auto progress = [&](const IterationRecord& r) {
    if (a.quiet) return;
    if (tty ? r.iteration % 5 == 0 : r.iteration % 100 == 0) {
      std::fprintf(stderr, "%siteration %5d  error %.4g  pose %.3f mm %.4f deg  %.3f ms%s", tty ? "\r" : "",
                   r.iteration, r.feature_error, r.translation_error_m * 1e3, r.rotation_error_deg, r.feature_ms,
                   tty ? "   " : "\n");
      std::fflush(stderr);
    }
  };
  if (!a.quiet)
    std::fprintf(stderr, "histvs servo: %s, %s feature, initial offset %.2f mm %.3f deg\n", s.name.c_str(),
                 sim::toString(s.feature).c_str(), s.init.head<3>().norm() * 1e3, s.init.tail<3>().norm() * 180 / M_PI);
  const sim::ScenarioRun run = sim::runScenario(s, progress);
  if (tty && !a.quiet) std::fprintf(stderr, "\n");
  const ServoSummary& summary = run.summary;

  nlohmann::json j = summaryJson(summary);
  j.update(setupJson(s, run.feature, run.texture));
  sim::writeFileAtomic(path("summary.json"), j.dump(2) + "\n");
  sim::writeFileAtomic(path("trajectory.csv"), trajectoryCsv(summary));
  sim::writeImageAtomic(path("desired.png"), run.desired);
  sim::writeImageAtomic(path("initial.png"), run.initial);
  sim::writeImageAtomic(path("final.png"), run.final_image);
  sim::writeImageAtomic(path("diff_initial.png"), differenceImage(run.initial, run.desired));
  sim::writeImageAtomic(path("diff_final.png"), differenceImage(run.final_image, run.desired));
  std::printf("%s: %s (report in %s)\n", s.name.c_str(), summary.briefReport().c_str(), a.out.c_str());
  return summary.converged ? 0 : 1;
}

}  // namespace

void addServoCommand(CLI::App& root, Run& run) {
  auto args = std::make_shared<ServoArgs>();
  CLI::App* c = root.add_subcommand("servo", "Run one closed-loop servo and write its report");
  std::string names;
  for (const auto& n : sim::scenarioNames()) names += (names.empty() ? "" : ", ") + n;
  c->add_option("--scenario", args->scenario, "Preset: " + names)->capture_default_str();
  c->add_option("--out", args->out, "Output folder for the report")->capture_default_str();
  c->add_option("--method", args->method,
                 "A whole method, as in histvs study compare: photometric | paper | bins-spline | bins-kernel | "
                 "kernel-photometric; the options below refine it");
  c->add_option("--feature", args->feature, "histogram | photometric");
  c->add_option("--finish", args->finish,
                 "Finishing stage after the histogram law: none | photometric (switch when |v|/Z and |w| stay "
                 "below the thresholds, or the histogram error stalls)");
  c->add_option("--switch-translation", args->switch_translation, "Switch threshold on |v|/Z (1/s)");
  c->add_option("--switch-rotation", args->switch_rotation, "Switch threshold on |w| (rad/s)");
  c->add_option("--switch-patience", args->switch_patience, "Consecutive slow iterations before the switch");
  c->add_option("--grid", args->grid, "Windows: G or GXxGY (1..16 each)");
  c->add_option("--bins", args->bins, "Histogram bins Nc (2..256)");
  c->add_option("--window", args->window, "cell | gaussian | cos2");
  c->add_option("--gaussian-sigma", args->gaussian_sigma, "Gaussian window sigma, fraction of the cell size");
  c->add_option("--sqrt-epsilon", args->sqrt_epsilon, "Regularisation of sqrt(p + eps) in the Matusita distance");
  c->add_option("--jacobian", args->jacobian, "spline (the paper) | kernel (MATH.md s.7)");
  c->add_option("--gradient", args->gradient, "central | sobel | visp7");
  c->add_option("--border", args->border, "Pixels left out on each side");
  c->add_option("--law", args->law, "Histogram law: rho (the paper) | bins (bin residuals)");
  c->add_option("--interaction", args->interaction, "current | desired");
  c->add_option("--depth", args->depth, "constant (the paper) | exact (the current view's depth map) | desired (the desired view's map)");
  c->add_option("--z", args->z, "Constant depth Z in metres (default: the desired distance)");
  c->add_option("--control", args->control, "gn | lm");
  c->add_option("--lambda", args->lambda, "Gain lambda (1/s)");
  c->add_option("--mu", args->mu, "LM damping mu");
  c->add_flag("--adaptive-mu", args->adaptive_mu,
              "LM damping that falls while the feature error falls and rises when it rises (--mu is the start)");
  c->add_option("--max-iterations", args->max_iterations, "Iteration limit");
  c->add_option("--dt", args->dt, "Sampling time (s)");
  c->add_option("--stop-velocity", args->stop_velocity, "Stop when |v| stays below this");
  c->add_option("--stop-error", args->stop_error, "Stop when the feature error falls to this (0: never)");
  c->add_option("--threads", args->threads, "Threads for the feature passes");
  c->add_option("--impl", args->impl, "Kernels: simd (default, vectorised) | scalar (the double reference)");
  c->add_option("--supersampling", args->supersampling, "k x k samples per pixel in the renderer");
  c->add_option("--init", args->init, "Initial camera in the desired frame: tx,ty,tz,rx,ry,rz (m, deg)");
  c->add_option("--scene", args->scene,
                 "A YAML scene for the ray caster (docs/scene-format.md) in place of the textured plane; the "
                 "desired camera looks at its origin along +z from --distance");
  c->add_option("--texture", args->texture, "Texture image file (default: Klimt from visp-images-data)");
  c->add_option("--plane-size", args->plane_size, "Plane size WxH in metres");
  c->add_option("--distance", args->distance, "Desired camera to plane distance (m)");
  c->add_option("--camera", args->camera, "Intrinsics px,py,u0,v0");
  c->add_option("--image-size", args->image_size, "Image size WxH in pixels");
  c->add_option("--desired-depth", args->desired_depth,
                 "Measured depth map of the desired view: 16-bit PNG/TIFF or raw float32 (.raw, .f32, .bin)");
  c->add_option("--depth-scale", args->depth_scale, "Metres per depth unit (default 0.001 for 16-bit, 1 for float32)");
  c->add_option("--depth-size", args->depth_size, "Size WxH of a raw float32 depth map (default: the image size)");
  c->add_option("--depth-edge-radius", args->depth_edge_radius,
                 "Occlusion-edge rule radius of both map modes (docs/derivation.md s.8; default 1, and 6 for the "
                 "desired map with current images; 0: off)");
  c->add_flag("--robust", args->robust,
              "Robust weights: histogram windows (bins law) and photometric pixels spoilt by an occluder or a local "
              "lighting change lose their say");
  c->add_flag("--normalize", args->normalize,
              "Intensity normalisation of both images for every stage (5th/95th percentiles to 32/224): undoes a "
              "global change of exposure");
  c->add_option("--coarse-sigma", args->coarse_sigma,
                 "Coarse-to-fine: a first histogram stage on images Gaussian-filtered with this sigma (px; 0: none)");
  c->add_option("--occlusion", args->occlusion, "Occluder covering this fraction of the image (0..1)");
  c->add_option("--occlusion-start", args->occlusion_start, "Iteration at which the occluder appears");
  c->add_option("--occlusion-centre", args->occlusion_centre, "Its centre x,y as fractions of the image size");
  c->add_option("--occlusion-velocity", args->occlusion_velocity, "Its motion vx,vy in pixels per iteration");
  c->add_option("--occlusion-travel", args->occlusion_travel, "Iterations it moves for, then stays");
  c->add_option("--occlusion-grey", args->occlusion_grey, "Uniform grey level of its face (-1: textured)");
  c->add_option("--light-gain", args->light_gain, "Lighting change: I' = gain I + offset + ramp (u/(W-1) - 1/2)");
  c->add_option("--light-offset", args->light_offset, "Lighting offset (grey levels)");
  c->add_option("--light-ramp", args->light_ramp, "Lighting gradient across the image width (grey levels)");
  c->add_option("--light-start", args->light_start, "Iteration at which the lighting changes");
  c->add_option("--noise", args->noise, "Gaussian sensor noise, sigma in grey levels");
  c->add_option("--noise-seed", args->noise_seed, "Seed of the noise");
  c->add_flag("--quiet", args->quiet, "No progress line");
  c->add_flag("--dry-run", args->dry_run, "Validate the options, print the resolved set-up as JSON, do not run");
  c->callback([&run, args] { run = [args] { return runServoCommand(*args); }; });
}

}  // namespace histvs::cli
