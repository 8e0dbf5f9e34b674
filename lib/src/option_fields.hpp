#pragma once
// The schema of a method's options: each options struct lists its fields
// once, in Schema<T>::visit(v, o), which calls the visitor `v` on every field
// with its JSON name, its Python name where it differs, its help text and,
// for a number, its range. JsonWriter turns the calls into a JSON object
// (report.cpp's toJson), JsonReader reads one back (method_json.cpp's
// methodFromJson), Describer lists the places and their help
// (describeOptions, histvs servo --list-options), RangeChecker is each
// validate()'s check of the ranges, and the Python module binds each
// struct's properties and writes their stub from the same calls
// (lib/python/fields.hpp, stub_fields.cpp), so none of them can drift from
// the others.
#include <nlohmann/json.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include "histvs/colour_servo_feature.hpp"
#include "histvs/control_law.hpp"
#include "histvs/error.hpp"
#include "histvs/histogram_servo_feature.hpp"
#include "histvs/method.hpp"
#include "histvs/mutual_information_servo_feature.hpp"
#include "histvs/names.hpp"
#include "histvs/orientation_servo_feature.hpp"
#include "histvs/photometric_servo_feature.hpp"
#include "histvs/prepared_depth.hpp"
#include "histvs/preprocessed_servo_feature.hpp"
#include "histvs/zncc_servo_feature.hpp"

namespace histvs::fields {

// The visitor's calls, for a field x with JSON name n and help text h:
//   v(n, x, h[, range])         a number, a bool or an enum (by its spelling);
//                               Python calls it n too; a number's Range is
//                               checked by checkRanges (validate())
//   v.renamed(n, p, x, h[, range])
//                               the same, called p in Python (and C++)
//   v.pair(n, pa, a, ha, pb, b, hb[, range])
//                               two ints written as [a, b], pa and pb in Python
//   v.flag(n, p, x, yes, no, h) a bool written as one of two words, p in Python
//   v.computed(n, x, shown, h[, range])
//                               written as `shown` (what the feature uses,
//                               e.g. the effective border), read into x
//   v.nested(n, x, h)           an options struct with a Schema of its own,
//                               written as an object
//   v.base(x)                   a base struct with a Schema of its own, its
//                               fields written among these (in Python too);
//                               it checks its own ranges (its validate())
//   v.shown(n, value)           written only (Python: a method of its own)
// A visitor that only writes may skip fields by reading() == false.
template <class T>
struct Schema;

template <class T, class = void>
struct HasSchema : std::false_type {};
template <class T>
struct HasSchema<T, std::void_t<decltype(Schema<T>::python)>> : std::true_type {};

// B, const when T is: a base of T as the visitor sees it.
template <class T, class B>
using same_const_t = std::conditional_t<std::is_const_v<T>, const B, B>;

template <class V, class T>
void of(V& v, T& o) {
  Schema<std::remove_const_t<T>>::visit(v, o);
}

// The values a number may take: lo..hi, lo itself excluded when `above`.
// Every double must be finite as well, with a range or without.
struct Range {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool above = false;
  bool bounded() const { return std::isfinite(lo) || std::isfinite(hi); }
};
constexpr Range in(double lo, double hi) { return {lo, hi, false}; }
constexpr Range atLeast(double lo) { return {lo, std::numeric_limits<double>::infinity(), false}; }
constexpr Range above(double lo, double hi = std::numeric_limits<double>::infinity()) { return {lo, hi, true}; }
// "in 1..16", "in [0, 20]", "in (0, 1]", "at least 1", "positive",
// "non-negative", "above 1": what a value must be, for the sentences and the help.
std::string rangeText(const Range& r, bool integral);
// The help text with what the range asks: "Windows along u. It must be in 1..16."
std::string withRange(const char* help, const Range& r, bool integral);

inline constexpr const char* kDepth = "Depth of the interaction: 'constant', 'exact' or 'desired'.";
inline constexpr const char* kDepthEdges = "The DepthEdgeOptions of the map modes.";
inline constexpr const char* kGradient = "Gradient filter: 'central', 'sobel' or 'visp7'.";
inline constexpr const char* kBorder = "Pixels left out on each side.";
inline constexpr const char* kImplementation = "'simd' (vectorised kernels) or 'scalar' (the double-precision references).";
inline constexpr const char* kWindow = "Window shape: 'cell', 'gaussian' or 'cos2'.";
inline constexpr const char* kThreads = "Threads for the pass; results are identical for any count.";
inline constexpr const char* kAtDesired = "The Jacobian at the desired image, constant over the run.";

// The fields of ImagePassOptions, in a kind's schema: its gradient filter
// (with `gradient_help`), the border written as `border` (the one the kind
// uses, which may raise o.border), with the kind's range, and the
// implementation.
template <class V, class T>
void imagePass(V& v, T& o, const char* gradient_help, int border, Range border_range = {}) {
  v("gradient", o.gradient, gradient_help);
  v.computed("border", o.border, border, kBorder, border_range);
  v("implementation", o.implementation, kImplementation);
}

// The fields of RobustWindowOptions, in a kind's schema: `robust` with
// what the kind weighs (`help`), and Tukey's constant.
template <class V, class T>
void robustWindows(V& v, T& o, const char* help) {
  v("robust", o.robust, help);
  v("tukey_c", o.tukey_c,
    "Robust weights' cut: what lies this many spreads (1.4826 MAD) above the median distance weighs nothing "
    "(docs/derivation.md [robust-windows]).",
    above(0, 100));
}

// The fields of DepthOptions, in a stage kind's schema.
template <class V, class T>
void depth(V& v, T& o) {
  v("depth", o.depth, kDepth);
  v.nested("depth_edges", o.depth_edges, kDepthEdges);
}

template <>
struct Schema<DepthEdgeOptions> {
  static constexpr const char* python = "DepthEdgeOptions";
  static constexpr const char* what = "Depth";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& o) {
    v("edge_radius", o.edge_radius,
      "Pixels this close to an occlusion edge take the nearest depth there (0 turns the rule off).", in(0, 16));
    v("desired_edge_radius", o.desired_edge_radius,
      "The same for the desired map used with the current images (the desired mode).", in(0, 16));
    v("edge_ratio", o.edge_ratio, "Neighbouring depths farther apart than this factor are an occlusion edge.", above(1));
    v("hole_radius", o.hole_radius, "A hole (depth 0) takes the largest depth within this many pixels.", in(0, 256));
  }
};

// The histogram grid's fields, shared by the intensity and colour stages.
template <>
struct Schema<HistogramGridOptions> {
  static constexpr const char* python = "HistogramGridOptions";
  static constexpr const char* what = "Histogram";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& g) {
    v.pair("grid", "grid_x", g.grid_x, "Windows along u.", "grid_y", g.grid_y, "Windows along v.", in(1, 16));
    v("bins", g.bins, "Histogram bins.", in(2, 256));
    v("spline_order", g.spline_order, "B-spline order; 2 (the hat) only.");
    v("window", g.window, kWindow);
    v("gaussian_sigma", g.gaussian_sigma, "Gaussian window sigma, as a fraction of the cell size.", above(0));
    v("jacobian", g.jacobian, "dp/dr form: 'kernel' (docs/derivation.md [kernel-form]) or 'spline' (the paper's).");
    imagePass(v, g, "Image gradient filter of the spline form: 'central', 'sobel' or 'visp7'.", g.effectiveBorder(),
              atLeast(0));
    v("sqrt_epsilon", g.sqrt_epsilon, "Regularisation of the square roots: sqrt(p + eps).", above(0));
    v("min_window_pixels", g.min_window_pixels, "The fewest pixels a window may hold.", atLeast(1));
    v("threads", g.threads, "Threads for the per-window pass; results are identical for any count.", in(1, 256));
  }
};

template <>
struct Schema<HistogramServoOptions> {
  static constexpr const char* python = "HistogramServoOptions";
  static constexpr const char* what = "Histogram stage";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& o) {
    v.base(static_cast<same_const_t<T, HistogramGridOptions>&>(o));
    v("law", o.law, "'bins' (Gauss-Newton on the bin residuals) or 'rho' (the paper's).");
    v.flag("interaction", "interaction_at_desired", o.interaction_at_desired, "desired", "current",
           "Take the bin-residual Jacobian at the desired image (bins law only).");
    depth(v, o);
    robustWindows(v, o,
                  "Tukey weights on each window's distance (bins law only; docs/derivation.md [robust-windows]).");
  }
};

template <>
struct Schema<PhotometricOptions> {
  static constexpr const char* python = "PhotometricOptions";
  static constexpr const char* what = "Photometric";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& p) {
    imagePass(v, p, kGradient, p.border);
    v.flag("interaction", "interaction_at_desired", p.interaction_at_desired, "desired", "current",
           "Take L_I from the desired image's gradient (constant over a run) instead of the current one.");
    v("threads", p.threads, kThreads, in(1, 256));
  }
};

template <>
struct Schema<PhotometricServoOptions> {
  static constexpr const char* python = "PhotometricServoOptions";
  static constexpr const char* what = "Photometric stage";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& o) {
    v.base(static_cast<same_const_t<T, PhotometricOptions>&>(o));
    depth(v, o);
    v("robust", o.robust, "Tukey weights on each pixel's error (docs/derivation.md [robust-pixels]).");
  }
};

template <>
struct Schema<ZnccServoOptions> {
  static constexpr const char* python = "ZnccServoOptions";
  static constexpr const char* what = "ZNCC";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& o) {
    v.pair("tiles", "tiles_x", o.tiles_x, "Tiles along u.", "tiles_y", o.tiles_y, "Tiles along v.", in(1, 32));
    imagePass(v, o, kGradient, o.border);
    v.flag("interaction", "interaction_at_desired", o.interaction_at_desired, "desired", "current",
           "L_I from the desired image instead of the current one.");
    v("min_sigma", o.min_sigma, "Tiles flatter than this (grey levels) are left out.", above(0));
    v.pair("valid", "valid_low", o.valid_low, "Pixels darker than this are left out.", "valid_high", o.valid_high,
           "Pixels brighter than this are left out.");
    v("plane", o.plane, "Remove a fitted plane per tile, not only the mean (docs/derivation.md [zncc-plane]).");
    robustWindows(v, o, "Tukey weights on the tiles (docs/derivation.md [robust-tiles]).");
    depth(v, o);
  }
};

template <>
struct Schema<OrientationServoOptions> {
  static constexpr const char* python = "OrientationServoOptions";
  static constexpr const char* what = "Orientation";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& o) {
    v.pair("grid", "grid_x", o.grid_x, "Windows along u.", "grid_y", o.grid_y, "Windows along v.", in(1, 16));
    v("bins", o.bins, "Angle bins over the circle.", in(4, 64));
    v("window", o.window, kWindow);
    v("jacobian", o.jacobian, "'kernel' (docs/derivation.md [orientation-kernel-form]) or 'spline'.");
    imagePass(v, o, kGradient, o.effectiveBorder(), atLeast(0));
    v("sqrt_epsilon", o.sqrt_epsilon, "sqrt(h + eps) in the residuals.", above(0));
    v.flag("interaction", "interaction_at_desired", o.interaction_at_desired, "desired", "current", kAtDesired);
    depth(v, o);
    robustWindows(v, o, "Tukey weights on the windows.");
  }
};

template <>
struct Schema<MutualInformationOptions> {
  static constexpr const char* python = "MutualInformationOptions";
  static constexpr const char* what = "MI";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& o) {
    v("bins", o.bins, "Bins over the grey levels.", in(2, 64));
    v("spline_order", o.spline_order, "B-spline order: 3 (quadratic) or 4 (cubic).", in(3, 4));
    v("jacobian", o.jacobian, "'spline' (the paper) or 'kernel'.");
    v("hessian", o.hessian, "Where the Hessian is taken: 'desired' or 'current'.");
    v("hessian_form", o.hessian_form, "'paper' or 'exact'.");
    v.pair("grid", "grid_x", o.grid_x, "Windows along u (1: one MI over the image).", "grid_y", o.grid_y,
           "Windows along v.", in(1, 16));
    v("window", o.window, kWindow);
    imagePass(v, o, kGradient, o.effectiveBorder(), atLeast(0));
  }
};

template <>
struct Schema<MutualInformationServoOptions> {
  static constexpr const char* python = "MutualInformationServoOptions";
  static constexpr const char* what = "MI stage";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& o) {
    v.base(static_cast<same_const_t<T, MutualInformationOptions>&>(o));
    depth(v, o);
  }
};

// The grid's options as the intensity stage spells them (the law is always
// bins), the colour space, and the planes it gives (written only).
template <>
struct Schema<ColourServoOptions> {
  static constexpr const char* python = "ColourServoOptions";
  static constexpr const char* what = "Colour";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& o) {
    v.base(static_cast<same_const_t<T, HistogramGridOptions>&>(o));
    v.flag("interaction", "interaction_at_desired", o.interaction_at_desired, "desired", "current", kAtDesired);
    depth(v, o);
    robustWindows(v, o, "Tukey weights on every plane's windows.");
    v("space", o.space, "'rgb', 'rg-chromaticity' or 'hue-saturation'.");
    v.shown("planes", o.planes());
  }
};

// A combined stage's own field; its features are written and read as
// whole stages by the stage's JSON (report.cpp, method_json.cpp), each part
// with its kind's schema.
template <>
struct Schema<CombinedServoOptions> {
  static constexpr const char* python = "CombinedServoOptions";
  static constexpr const char* what = "Combined stage";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& o) {
    v("weighting", o.weighting,
      "How the stacked features are weighted: 'none', 'residual-count' or 'desired-trace' (docs/derivation.md "
      "[combined-stage]).");
  }
};

// A stage's preprocessing, written beside its kind's options.
template <>
struct Schema<Preprocessing> {
  static constexpr const char* python = "Preprocessing";
  static constexpr const char* what = "Preprocessing";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& p) {
    v.renamed("blur_sigma_px", "blur_sigma", p.blur_sigma,
              "Gaussian pre-filter, pixels; 0: none (docs/derivation.md [gaussian-prefilter]).", in(0, 20));
    v("normalize", p.normalize, "Intensity normalisation after the blur (docs/derivation.md [intensity-normalisation]).");
    v("track_light", p.track_light,
      "Light tracking before the normalisation, which it needs (docs/derivation.md [light-tracking]).");
  }
};

// The adaptive damping's bounds and factors are written when it is on.
template <>
struct Schema<ControlOptions> {
  static constexpr const char* python = "ControlOptions";
  static constexpr const char* what = "Control";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& o) {
    v("law", o.law, "'gauss-newton' or 'levenberg-marquardt'.");
    v.renamed("lambda", "lambda_", o.lambda,
              "Gain, 1/s (docs/derivation.md [delay-stability]: lambda dt = 0.3 holds with 0 to 2 periods of delay); "
              "lambda_ in Python.",
              above(0));
    v("mu", o.mu, "LM damping; larger is closer to steepest descent.", atLeast(0));
    v("mu_switch_iteration", o.mu_switch_iteration,
      "mu becomes mu_final from this iteration on (-1: never), as ViSP's photometric example does.");
    v("mu_final", o.mu_final, "The damping after mu_switch_iteration.", atLeast(0));
    v("adaptive_mu", o.adaptive_mu,
      "Damping that falls while the feature error falls and rises when it rises (mu is its start).");
    v("max_step", o.max_step,
      "A period moves the camera by at most max_step Z and turns it by at most max_step rad (0: no bound; "
      "docs/derivation.md [step-bound]).",
      atLeast(0));
    if (v.reading() || o.adaptive_mu) {
      v("mu_min", o.mu_min, "Adaptive damping's floor.", atLeast(0));
      v("mu_max", o.mu_max, "Adaptive damping's ceiling (at least mu_min).", atLeast(0));
      v("mu_decrease", o.mu_decrease, "Factor after an iteration whose error fell.", above(0, 1));
      v("mu_increase", o.mu_increase, "Factor after an iteration whose error rose.", atLeast(1));
    }
  }
};

template <>
struct Schema<SwitchRule> {
  static constexpr const char* python = "SwitchRule";
  static constexpr const char* what = "Switch";  // in the sentences
  template <class V, class T>
  static void visit(V& v, T& r) {
    v.renamed("translation_over_z", "translation", r.translation, "Threshold on |v| / Z, 1/s.", atLeast(0));
    v("rotation", r.rotation, "Threshold on |w|, rad/s.", atLeast(0));
    v("patience", r.patience, "Consecutive iterations below both.", atLeast(1));
    v.shown("or", std::string("a stopping rule fires before the last stage"));
  }
};

// Every struct with a schema, for what visits them all (the stub's writer,
// the schema test).
using Schemas = std::tuple<DepthEdgeOptions, HistogramGridOptions, PhotometricOptions, HistogramServoOptions,
                           PhotometricServoOptions, ZnccServoOptions, OrientationServoOptions,
                           MutualInformationOptions, MutualInformationServoOptions, ColourServoOptions,
                           CombinedServoOptions, Preprocessing, ControlOptions, SwitchRule>;

// Builds a JSON object from the fields.
class JsonWriter {
 public:
  static constexpr bool reading() { return false; }
  template <class T>
  void operator()(const char* name, const T& x, const char*, Range = {}) {
    if constexpr (std::is_enum_v<T>)
      j_[name] = toString(x);
    else
      j_[name] = x;
  }
  template <class T>
  void renamed(const char* name, const char*, const T& x, const char* help, Range = {}) {
    (*this)(name, x, help);
  }
  void pair(const char* name, const char*, int a, const char*, const char*, int b, const char*, Range = {}) {
    j_[name] = {a, b};
  }
  void flag(const char* name, const char*, bool x, const char* yes, const char* no, const char*) {
    j_[name] = x ? yes : no;
  }
  template <class T>
  void computed(const char* name, const T&, const T& shown, const char*, Range = {}) {
    j_[name] = shown;
  }
  template <class T>
  void shown(const char* name, const T& x) {
    j_[name] = x;
  }
  template <class T>
  void nested(const char* name, const T& x, const char*) {
    JsonWriter w;
    of(w, x);
    j_[name] = w.take();
  }
  template <class T>
  void base(const T& x) {
    of(*this, x);
  }
  nlohmann::json take() { return std::move(j_); }

 private:
  nlohmann::json j_ = nlohmann::json::object();
};

// Reads the fields present in a JSON object into a struct, leaving the
// others as they are; a key no field names, or a value of the wrong type,
// is an InvalidArgument naming it and `what` (e.g. "stage 1 (histogram)").
class JsonReader {
 public:
  JsonReader(const nlohmann::json& j, std::string what);
  static constexpr bool reading() { return true; }

  template <class T>
  void operator()(const char* name, T& x, const char* = nullptr, Range = {}) {
    const nlohmann::json* v = take(name);
    if (!v) return;
    if constexpr (std::is_enum_v<T>) {
      x = parse<T>(text(name, *v));
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!v->is_boolean()) bad(name, *v, "true or false");
      x = v->get<bool>();
    } else if constexpr (std::is_integral_v<T>) {
      x = integer(name, *v);
    } else {
      x = number(name, *v);
    }
  }
  template <class T>
  void renamed(const char* name, const char*, T& x, const char*, Range = {}) {
    (*this)(name, x);
  }
  void pair(const char* name, const char*, int& a, const char*, const char*, int& b, const char*, Range = {});
  void flag(const char* name, const char*, bool& x, const char* yes, const char* no, const char*);
  template <class T>
  void computed(const char* name, T& x, const T&, const char*, Range = {}) {
    (*this)(name, x);
  }
  template <class T>
  void shown(const char* name, const T&) {
    take(name);
  }
  template <class T>
  void nested(const char* name, T& x, const char*) {
    const nlohmann::json* v = take(name);
    if (!v) return;
    JsonReader r(*v, what_ + ", " + name);
    of(r, x);
    r.finish();
  }
  template <class T>
  void base(T& x) {
    of(*this, x);
  }
  // Throws naming the first key no field took.
  void finish() const;

  // The value of `name`, marked as read; nullptr when absent.
  const nlohmann::json* take(const char* name);

 private:
  [[noreturn]] void bad(const char* name, const nlohmann::json& v, const char* expected) const;
  std::string text(const char* name, const nlohmann::json& v) const;
  long long integer(const char* name, const nlohmann::json& v) const;
  double number(const char* name, const nlohmann::json& v) const;

  const nlohmann::json& j_;
  std::string what_;
  std::vector<std::string> taken_;
};

// The help of every field under its JSON name, nested objects as
// "name.field", for describeOptions.
class Describer {
 public:
  explicit Describer(std::string prefix = "") : prefix_(std::move(prefix)) {}
  static constexpr bool reading() { return true; }
  template <class T>
  void operator()(const char* name, const T&, const char* help, Range r = {}) {
    add(name, withRange(help, r, std::is_integral_v<T>));
  }
  template <class T>
  void renamed(const char* name, const char*, const T&, const char* help, Range r = {}) {
    add(name, withRange(help, r, std::is_integral_v<T>));
  }
  void pair(const char* name, const char* a, int, const char* ha, const char* b, int, const char* hb, Range r = {}) {
    add(name, withRange((std::string("[") + a + ", " + b + "]: " + ha + " " + hb).c_str(), r, true));
  }
  void flag(const char* name, const char*, bool, const char* yes, const char* no, const char* help) {
    add(name, std::string("'") + yes + "' or '" + no + "': " + help);
  }
  template <class T>
  void computed(const char* name, const T&, const T&, const char* help, Range r = {}) {
    add(name, withRange(help, r, std::is_integral_v<T>));
  }
  template <class T>
  void shown(const char*, const T&) {}
  template <class T>
  void nested(const char* name, const T& x, const char*) {
    Describer d(prefix_ + name + ".");
    of(d, x);
    for (auto& e : d.take()) help_.push_back(std::move(e));
  }
  template <class T>
  void base(const T& x) {
    of(*this, x);
  }
  std::vector<std::pair<std::string, std::string>> take() { return std::move(help_); }

 private:
  void add(const char* name, std::string help) { help_.emplace_back(prefix_ + name, std::move(help)); }
  std::string prefix_;
  std::vector<std::pair<std::string, std::string>> help_;
};

// Calls f on the field of `o` that Python (and C++) names `name`: a leaf,
// a nested struct, or a base's field. The Python bindings reach each property
// through it (lib/python/fields.hpp).
template <class F>
class Locate {
 public:
  Locate(const char* name, F& f) : name_(name), f_(f) {}
  static constexpr bool reading() { return true; }
  template <class X>
  void operator()(const char* n, X& x, const char*, Range = {}) {
    at(n, x);
  }
  template <class X>
  void renamed(const char*, const char* p, X& x, const char*, Range = {}) {
    at(p, x);
  }
  void pair(const char*, const char* a, int& x, const char*, const char* b, int& y, const char*, Range = {}) {
    at(a, x);
    at(b, y);
  }
  void flag(const char*, const char* p, bool& x, const char*, const char*, const char*) { at(p, x); }
  template <class X>
  void computed(const char* n, X& x, const X&, const char*, Range = {}) {
    at(n, x);
  }
  template <class X>
  void shown(const char*, const X&) {}
  template <class X>
  void nested(const char* n, X& x, const char*) {
    at(n, x);
  }
  template <class X>
  void base(X& x) {
    of(*this, x);
  }

 private:
  template <class X>
  void at(const char* n, X& x) {
    if (std::strcmp(n, name_) == 0) f_(x);
  }
  const char* name_;
  F& f_;
};

// The field of type X that Python names `name` in `o`.
template <class X, class T>
X& field(T& o, const char* name) {
  X* found = nullptr;
  auto f = [&](auto& x) {
    if constexpr (std::is_same_v<std::decay_t<decltype(x)>, X>) found = &x;
  };
  Locate<decltype(f)> locate(name, f);
  of(locate, o);
  return *found;  // the name came from the same schema, for the same type
}

// Checks every number of a struct against its Range (and every double for
// being finite), throwing InvalidArgument with a sentence that names the
// field by its JSON name: "Histogram bins must be in 2..256, got 1." Nested
// structs and bases check their own (their validate()).
class RangeChecker {
 public:
  explicit RangeChecker(const char* what) : what_(what) {}
  static constexpr bool reading() { return true; }
  template <class T>
  void operator()(const char* name, const T& x, const char*, Range r = {}) {
    check(name, x, r);
  }
  template <class T>
  void renamed(const char* name, const char*, const T& x, const char*, Range r = {}) {
    check(name, x, r);  // the JSON's name, which --set and the method files use
  }
  void pair(const char*, const char* a, int x, const char*, const char* b, int y, const char*, Range r = {}) {
    check(a, x, r);
    check(b, y, r);
  }
  void flag(const char*, const char*, bool, const char*, const char*, const char*) {}
  template <class T>
  void computed(const char* name, const T& x, const T&, const char*, Range r = {}) {
    check(name, x, r);
  }
  template <class T>
  void shown(const char*, const T&) {}
  template <class T>
  void nested(const char*, const T&, const char*) {}
  template <class T>
  void base(const T&) {}

 private:
  template <class T>
  void check(const char* name, const T& x, const Range& r) const {
    if constexpr (std::is_arithmetic_v<T> && !std::is_same_v<T, bool>) {
      const double d = static_cast<double>(x);
      if (!(std::isfinite(d) && (r.above ? d > r.lo : d >= r.lo) && d <= r.hi))
        fail(name, d, r, std::is_integral_v<T>);
    }
  }
  [[noreturn]] void fail(const char* name, double value, const Range& r, bool integral) const;
  const char* what_;
};

// validate()'s check of the ranges its struct's schema declares.
template <class T>
void checkRanges(const T& o) {
  RangeChecker c(Schema<T>::what);
  of(c, o);
}

}  // namespace histvs::fields
