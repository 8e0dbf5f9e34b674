// The options' schema (lib/src/option_fields.hpp) against validate(): every
// range a field declares is what its struct's validate() enforces, at both
// ends, with a sentence naming the field; and every double is refused when
// it is not finite; and the fields every kind shares are one struct each.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>
#include <tuple>
#include <utility>
#include <variant>
#include <vector>

#include "histvs/report.hpp"
#include "option_fields.hpp"

using namespace histvs;
using fields::Schema;

namespace {

// A number of a struct's schema: its JSON name (the sentences'), its range,
// and how to set it (through fields::field, by its Python name).
template <class T>
struct Field {
  std::string name;
  fields::Range range;
  bool integral;
  std::function<void(T&, double)> set;
};

// The numbers of T's schema.
template <class T>
class Collect {
 public:
  static constexpr bool reading() { return true; }
  template <class X>
  void operator()(const char* n, const X&, const char*, fields::Range r = {}) {
    add<X>(n, n, r);
  }
  template <class X>
  void renamed(const char* n, const char* p, const X&, const char*, fields::Range r = {}) {
    add<X>(n, p, r);
  }
  void pair(const char*, const char* a, int, const char*, const char* b, int, const char*, fields::Range r = {}) {
    add<int>(a, a, r);
    add<int>(b, b, r);
  }
  void flag(const char*, const char*, bool, const char*, const char*, const char*) {}
  template <class X>
  void computed(const char* n, const X&, const X&, const char*, fields::Range r = {}) {
    add<X>(n, n, r);
  }
  template <class X>
  void shown(const char*, const X&) {}
  template <class X>
  void nested(const char*, const X&, const char*) {}
  template <class X>
  void base(const X&) {}
  std::vector<Field<T>> out;

 private:
  template <class X>
  void add(const char* json, const char* python, fields::Range r) {
    if constexpr (std::is_arithmetic_v<X> && !std::is_same_v<X, bool>)
      out.push_back({json, r, std::is_integral_v<X>,
                     [python](T& o, double v) { fields::field<X>(o, python) = static_cast<X>(v); }});
  }
};

template <class T>
std::string refusal(const Field<T>& f, double value) {
  T o{};
  f.set(o, value);
  try {
    o.validate();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "";
}

template <class T>
int checkOne() {
  Collect<T> c;
  T prototype{};
  fields::of(c, prototype);
  int ranged = 0;
  for (const Field<T>& f : c.out) {
    SCOPED_TRACE(std::string(fields::Schema<T>::python) + "." + f.name);
    const fields::Range& r = f.range;
    if (!f.integral) {
      EXPECT_NE(refusal(f, std::nan("")), "");
    }
    if (!r.bounded()) continue;
    ++ranged;
    std::vector<double> outside, inside;
    if (std::isfinite(r.lo)) {
      outside.push_back(r.above ? r.lo : r.lo - 1);
      inside.push_back(r.above ? r.lo + (std::isfinite(r.hi) ? (r.hi - r.lo) / 2 : 1) : r.lo);
    }
    if (std::isfinite(r.hi)) {
      outside.push_back(r.hi + 1);
      inside.push_back(r.hi);
    }
    for (double v : outside) {
      const std::string said = refusal(f, v);
      EXPECT_NE(said.find(std::string(" ") + f.name + " must be " + fields::rangeText(r, f.integral)),
                std::string::npos)
          << v << ": " << said;
    }
    for (double v : inside) EXPECT_EQ(refusal(f, v), "") << v;
  }
  return ranged;
}

}  // namespace

TEST(OptionSchema, EveryDeclaredRangeIsWhatValidateEnforces) {
  int ranged = 0;
  std::apply([&](auto... p) { ((ranged += checkOne<decltype(p)>()), ...); }, fields::Schemas{});
  EXPECT_GE(ranged, 35);
}

TEST(OptionSchema, TheHelpSaysWhatTheRangeAsks) {
  EXPECT_EQ(fields::withRange("Histogram bins.", fields::in(2, 256), true), "Histogram bins. It must be in 2..256.");
  EXPECT_EQ(fields::rangeText(fields::above(0, 1), false), "in (0, 1]");
  EXPECT_EQ(fields::rangeText(fields::in(0, 20), false), "in [0, 20]");
  EXPECT_EQ(fields::rangeText(fields::atLeast(0), false), "non-negative");
  EXPECT_EQ(fields::rangeText(fields::above(0), false), "positive");
  EXPECT_EQ(fields::rangeText(fields::above(1), false), "above 1");
  EXPECT_EQ(fields::rangeText(fields::atLeast(1), true), "at least 1");
  EXPECT_EQ(fields::withRange("Any.", {}, true), "Any.");
}

// The fields every feature has are one struct each, a base of every kind's
// options: set through the base, each reaches the kind's JSON under the one
// name the schema gives it.
TEST(OptionSchema, EveryKindHoldsTheSharedFieldsInOneStructEach) {
  auto check = [](auto o) {
    using T = decltype(o);
    static_assert(std::is_base_of_v<ImagePassOptions, T> && std::is_base_of_v<DepthOptions, T>);
    const nlohmann::json before = toJson(o);
    ImagePassOptions& pass = o;
    DepthOptions& depth = o;
    pass.gradient = pass.gradient == GradientFilter::sobel ? GradientFilter::central : GradientFilter::sobel;
    pass.border = 14;
    pass.implementation = Implementation::scalar;
    depth.depth = DepthMode::exact;
    depth.depth_edges.hole_radius = 3;
    const nlohmann::json after = toJson(o);
    const char* kind = Schema<T>::python;
    EXPECT_NE(after["gradient"], before["gradient"]) << kind;
    EXPECT_EQ(after["gradient"], toString(pass.gradient)) << kind;
    EXPECT_EQ(after["border"], 14) << kind;
    EXPECT_EQ(after["implementation"], "scalar") << kind;
    EXPECT_EQ(after["depth"], "exact") << kind;
    EXPECT_EQ(after["depth_edges"]["hole_radius"], 3) << kind;
  };
  // Every feature kind, as FeatureOptions lists them: a kind added there is checked too.
  [&]<std::size_t... I>(std::index_sequence<I...>) {
    (check(std::variant_alternative_t<I, FeatureOptions>{}), ...);
  }(std::make_index_sequence<std::variant_size_v<FeatureOptions>>{});
}
