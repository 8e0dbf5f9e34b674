#pragma once
// Each options struct of a method lists its fields once, in a function
// template `fields(v, o)` that calls the visitor `v` on every field with its
// JSON name. JsonWriter turns the calls into a JSON object (report.cpp's
// toJson), JsonReader reads one back (method_json.cpp's methodFromJson), so
// the two directions cannot drift apart.
#include <nlohmann/json.hpp>
#include <string>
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

// The visitor's calls, for a field x named n:
//   v(n, x)                   a number, a bool or an enum (by its spelling)
//   v.pair(n, a, b)           two ints as [a, b]
//   v.flag(n, x, yes, no)     a bool spelled as one of two words
//   v.computed(n, x, shown)   written as `shown` (what the feature uses,
//                             e.g. the effective border), read into x
//   v.nested(n, x)            an options struct with fields() of its own

template <class V, class T>
void depthEdges(V& v, T& o) {
  v("edge_radius", o.edge_radius);
  v("desired_edge_radius", o.desired_edge_radius);
  v("edge_ratio", o.edge_ratio);
  v("hole_radius", o.hole_radius);
}

// The histogram grid's fields, shared by the intensity and colour stages.
template <class V, class G>
void grid(V& v, G& g) {
  v.pair("grid", g.grid_x, g.grid_y);
  v("bins", g.bins);
  v("spline_order", g.spline_order);
  v("window", g.window);
  v("gaussian_sigma", g.gaussian_sigma);
  v("jacobian", g.jacobian);
  v("gradient", g.gradient);
  v.computed("border", g.border, g.effectiveBorder());
  v("sqrt_epsilon", g.sqrt_epsilon);
  v("min_window_pixels", g.min_window_pixels);
  v("threads", g.threads);
  v("implementation", g.implementation);
}

template <class V, class T>
void histogram(V& v, T& o) {
  grid(v, o.grid);
  v("law", o.law);
  v.flag("interaction", o.interaction_at_desired, "desired", "current");
  v("depth", o.depth);
  v.nested("depth_edges", o.depth_edges);
  v("robust", o.robust);
}

template <class V, class T>
void photometric(V& v, T& o) {
  v("gradient", o.photometric.gradient);
  v("border", o.photometric.border);
  v.flag("interaction", o.photometric.interaction_at_desired, "desired", "current");
  v("threads", o.photometric.threads);
  v("implementation", o.photometric.implementation);
  v("depth", o.depth);
  v.nested("depth_edges", o.depth_edges);
  v("robust", o.robust);
}

template <class V, class T>
void zncc(V& v, T& o) {
  v.pair("tiles", o.tiles_x, o.tiles_y);
  v("gradient", o.gradient);
  v("border", o.border);
  v.flag("interaction", o.interaction_at_desired, "desired", "current");
  v("min_sigma", o.min_sigma);
  v.pair("valid", o.valid_low, o.valid_high);
  v("plane", o.plane);
  v("robust", o.robust);
  v("implementation", o.implementation);
  v("depth", o.depth);
  v.nested("depth_edges", o.depth_edges);
}

template <class V, class T>
void orientation(V& v, T& o) {
  v.pair("grid", o.grid_x, o.grid_y);
  v("bins", o.bins);
  v("window", o.window);
  v("jacobian", o.jacobian);
  v("gradient", o.gradient);
  v.computed("border", o.border, o.effectiveBorder());
  v("sqrt_epsilon", o.sqrt_epsilon);
  v.flag("interaction", o.interaction_at_desired, "desired", "current");
  v("depth", o.depth);
  v.nested("depth_edges", o.depth_edges);
  v("robust", o.robust);
  v("implementation", o.implementation);
}

template <class V, class T>
void mutualInformation(V& v, T& o) {
  v("bins", o.mi.bins);
  v("spline_order", o.mi.spline_order);
  v("jacobian", o.mi.jacobian);
  v("hessian", o.mi.hessian);
  v("hessian_form", o.mi.hessian_form);
  v.pair("grid", o.mi.grid_x, o.mi.grid_y);
  v("window", o.mi.window);
  v("gradient", o.mi.gradient);
  v.computed("border", o.mi.border, o.mi.effectiveBorder());
  v("implementation", o.mi.implementation);
  v("depth", o.depth);
  v.nested("depth_edges", o.depth_edges);
}

// The grid's options as the intensity stage spells them (the law is always
// bins), the colour space, and the planes it gives (written only).
template <class V, class T>
void colour(V& v, T& o) {
  grid(v, o.grid);
  v.flag("interaction", o.interaction_at_desired, "desired", "current");
  v("depth", o.depth);
  v.nested("depth_edges", o.depth_edges);
  v("robust", o.robust);
  v("space", o.space);
  v.shown("planes", o.planes());
}

// A stage's preprocessing, written beside its kind's options.
template <class V, class T>
void preprocessing(V& v, T& p) {
  v("blur_sigma_px", p.blur_sigma);
  v("normalize", p.normalize);
  v("track_light", p.track_light);
}

// The adaptive damping's bounds and factors are written when it is on.
template <class V, class T>
void control(V& v, T& o) {
  v("law", o.law);
  v("lambda", o.lambda);
  v("mu", o.mu);
  v("mu_switch_iteration", o.mu_switch_iteration);
  v("mu_final", o.mu_final);
  v("adaptive_mu", o.adaptive_mu);
  v("max_step", o.max_step);
  if (v.reading() || o.adaptive_mu) {
    v("mu_min", o.mu_min);
    v("mu_max", o.mu_max);
    v("mu_decrease", o.mu_decrease);
    v("mu_increase", o.mu_increase);
  }
}

template <class V, class T>
void switchRule(V& v, T& r) {
  v("translation_over_z", r.translation);
  v("rotation", r.rotation);
  v("patience", r.patience);
  v.shown("or", std::string("a stopping rule fires before the last stage"));
}

// The nested structs' field lists, by type.
template <class V>
void of(V& v, const DepthEdgeOptions& o) {
  depthEdges(v, o);
}
template <class V>
void of(V& v, DepthEdgeOptions& o) {
  depthEdges(v, o);
}

// Builds a JSON object from the fields.
class JsonWriter {
 public:
  static constexpr bool reading() { return false; }
  template <class T>
  void operator()(const char* name, const T& x) {
    if constexpr (std::is_enum_v<T>)
      j_[name] = toString(x);
    else
      j_[name] = x;
  }
  void pair(const char* name, int a, int b) { j_[name] = {a, b}; }
  void flag(const char* name, bool x, const char* yes, const char* no) { j_[name] = x ? yes : no; }
  template <class T>
  void computed(const char* name, const T&, const T& shown) {
    j_[name] = shown;
  }
  template <class T>
  void shown(const char* name, const T& x) {
    j_[name] = x;
  }
  template <class T>
  void nested(const char* name, const T& x) {
    JsonWriter w;
    of(w, x);
    j_[name] = w.take();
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
  void operator()(const char* name, T& x) {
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
  void pair(const char* name, int& a, int& b);
  void flag(const char* name, bool& x, const char* yes, const char* no);
  template <class T>
  void computed(const char* name, T& x, const T&) {
    (*this)(name, x);
  }
  template <class T>
  void shown(const char* name, const T&) {
    take(name);
  }
  template <class T>
  void nested(const char* name, T& x) {
    const nlohmann::json* v = take(name);
    if (!v) return;
    JsonReader r(*v, what_ + ", " + name);
    of(r, x);
    r.finish();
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

}  // namespace histvs::fields
