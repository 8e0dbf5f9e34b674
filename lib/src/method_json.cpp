#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <utility>

#include "histvs/method_file.hpp"
#include "option_fields.hpp"

namespace histvs {

namespace fields {

JsonReader::JsonReader(const nlohmann::json& j, std::string what) : j_(j), what_(std::move(what)) {
  if (!j_.is_object()) detail::fail(what_, " must be a JSON object, got ", j_.dump(), ".");
}

const nlohmann::json* JsonReader::take(const char* name) {
  const auto it = j_.find(name);
  if (it == j_.end()) return nullptr;
  taken_.emplace_back(name);
  return &*it;
}

void JsonReader::finish() const {
  for (const auto& [key, value] : j_.items())
    if (std::find(taken_.begin(), taken_.end(), key) == taken_.end())
      detail::fail(what_, ": no option is called '", key, "'.");
}

void JsonReader::bad(const char* name, const nlohmann::json& v, const char* expected) const {
  detail::fail(what_, ": '", name, "' must be ", expected, ", got ", v.dump(), ".");
}

std::string JsonReader::text(const char* name, const nlohmann::json& v) const {
  if (!v.is_string()) bad(name, v, "a word");
  return v.get<std::string>();
}

long long JsonReader::integer(const char* name, const nlohmann::json& v) const {
  if (v.is_number_integer() && v.get<long long>() >= std::numeric_limits<int>::min() &&
      v.get<long long>() <= std::numeric_limits<int>::max())
    return v.get<long long>();
  if (v.is_number_float()) {
    const double d = v.get<double>();
    if (std::isfinite(d) && d == std::floor(d) && std::abs(d) <= std::numeric_limits<int>::max())
      return static_cast<long long>(d);
  }
  bad(name, v, "a whole number");
}

double JsonReader::number(const char* name, const nlohmann::json& v) const {
  if (!v.is_number() || !std::isfinite(v.get<double>())) bad(name, v, "a finite number");
  return v.get<double>();
}

void JsonReader::pair(const char* name, const char*, int& a, const char*, const char*, int& b, const char*, Range) {
  const nlohmann::json* v = take(name);
  if (!v) return;
  if (!v->is_array() || v->size() != 2) bad(name, *v, "two whole numbers, [a, b]");
  a = static_cast<int>(integer(name, (*v)[0]));
  b = static_cast<int>(integer(name, (*v)[1]));
}

void JsonReader::flag(const char* name, const char*, bool& x, const char* yes, const char* no, const char*) {
  const nlohmann::json* v = take(name);
  if (!v) return;
  const std::string t = text(name, *v);
  if (t != yes && t != no) detail::fail(what_, ": '", name, "' must be '", yes, "' or '", no, "', got '", t, "'.");
  x = t == yes;
}

}  // namespace fields

namespace {

// The options of a feature from the object r reads.
void readFeature(fields::JsonReader& r, FeatureOptions& f) {
  std::visit([&](auto& o) { fields::of(r, o); }, f);
}

StageKind kindOf(const nlohmann::json& j, const std::string& what) {
  if (!j.is_object()) detail::fail(what, " must be a JSON object, got ", j.dump(), ".");
  const auto it = j.find("kind");
  if (it == j.end() || !it->is_string())
    detail::fail(what, " must say its \"kind\" (one of the stage kinds: histogram, photometric, ...).");
  return parse<StageKind>(it->get<std::string>());
}

ControlOptions controlFrom(const nlohmann::json& j, const std::string& what) {
  ControlOptions c;
  fields::JsonReader r(j, what);
  fields::of(r, c);
  r.finish();
  return c;
}

Stage stageFrom(const nlohmann::json& j, const std::string& place) {
  const StageKind kind = kindOf(j, place);
  const std::string what = place + " (" + toString(kind) + ")";
  Stage s(kind);
  fields::JsonReader r(j, what);
  r.take("kind");
  r.take("name");  // written from the stage's options; nothing to read
  fields::of(r, s.preprocessing);
  if (const nlohmann::json* c = r.take("control"); c && !c->is_null()) s.control = controlFrom(*c, what + ", control");
  if (kind == StageKind::combined) {
    CombinedServoOptions c;
    fields::of(r, c);
    const nlohmann::json* parts = r.take("features");
    if (!parts || !parts->is_array())
      detail::fail(what, ": \"features\" must list the stacked stages, each as a stage's JSON.");
    for (std::size_t i = 0; i < parts->size(); ++i) {
      const std::string part = what + ", feature " + std::to_string(i + 1);
      const StageKind k = kindOf((*parts)[i], part);
      if (k == StageKind::combined) detail::fail(part, ": a combined stage cannot stack another combined stage.");
      fields::JsonReader pr((*parts)[i], part + " (" + toString(k) + ")");
      // Each part is written as a whole stage: its kind, name, preprocessing
      // and law are the combined stage's.
      for (const char* shared : {"kind", "name", "blur_sigma_px", "normalize", "track_light", "control"}) pr.take(shared);
      FeatureOptions f = featureOptions(k);
      readFeature(pr, f);
      pr.finish();
      c.features.push_back(std::move(f));
    }
    s.options = std::move(c);
  } else {
    FeatureOptions f = featureOptions(kind);
    readFeature(r, f);
    std::visit([&](auto& o) { s.options = std::move(o); }, f);
  }
  r.finish();
  try {
    s.validate();
  } catch (const InvalidArgument& e) {
    detail::fail(what, ": ", e.what());
  }
  return s;
}

}  // namespace

Stage stageFromJson(const nlohmann::json& j) { return stageFrom(j, "The stage"); }

ControlOptions controlFromJson(const nlohmann::json& j) {
  ControlOptions c = controlFrom(j, "The law");
  c.validate();
  return c;
}

Method methodFromJson(const nlohmann::json& j) {
  if (!j.is_object()) detail::fail("A method must be a JSON object with \"stages\", got ", j.dump(), ".");
  Method m;
  fields::JsonReader r(j, "The method");
  if (const nlohmann::json* name = r.take("name")) {
    if (!name->is_string()) detail::fail("The method's \"name\" must be a word, got ", name->dump(), ".");
    m.name = name->get<std::string>();
  }
  const nlohmann::json* stages = r.take("stages");
  if (!stages || !stages->is_array() || stages->empty())
    detail::fail("The method must list its \"stages\" (one JSON object per stage).");
  m.stages.clear();
  for (std::size_t i = 0; i < stages->size(); ++i)
    m.stages.push_back(stageFrom((*stages)[i], "The method's stage " + std::to_string(i + 1)));
  if (const nlohmann::json* c = r.take("control")) m.control = controlFrom(*c, "The method's control");
  if (const nlohmann::json* sw = r.take("switch")) {
    fields::JsonReader sr(*sw, "The method's switch");
    fields::of(sr, m.switch_rule);
    sr.finish();
  }
  r.finish();
  m.validate();
  return m;
}

Method loadMethodFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) detail::fail("The method file '", path, "' cannot be read.");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    detail::fail("The method file '", path, "' is not JSON: ", e.what());
  }
  return methodFromFile(std::move(j), path);
}

Method methodFromFile(nlohmann::json j, const std::string& path) {
  // A run's summary.json or a dry run's output holds the method under
  // "servo" or at "method".
  if (j.is_object() && !j.contains("stages")) {
    if (j.contains("method") && j["method"].is_object()) {
      j = j["method"];
    } else if (j.contains("servo") && j["servo"].is_object() && j["servo"].contains("method")) {
      j = j["servo"]["method"];
    }
  }
  try {
    return methodFromJson(j);
  } catch (const InvalidArgument& e) {
    detail::fail("The method file '", path, "': ", e.what());
  }
}

}  // namespace histvs
