#include <algorithm>
#include <cctype>
#include <optional>
#include <string>
#include <vector>

#include "histvs/error.hpp"
#include "histvs/method_file.hpp"
#include "histvs/report.hpp"
#include "option_fields.hpp"

namespace histvs {

namespace {

std::vector<std::string> split(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) return parts;
    start = dot + 1;
  }
}

// The entry of an array that a part of a place names, counted from 1; none
// when the part is not such a count.
std::optional<std::size_t> entry(const nlohmann::json& array, const std::string& part) {
  if (part.empty() || part.size() > 5 ||
      !std::all_of(part.begin(), part.end(), [](unsigned char c) { return std::isdigit(c); }))
    return std::nullopt;
  const std::size_t k = std::stoul(part);
  if (k < 1 || k > array.size()) return std::nullopt;
  return k - 1;
}

std::string keysOf(const nlohmann::json& j) {
  std::string out;
  for (const auto& [k, v] : j.items()) out += (out.empty() ? "" : ", ") + k;
  return out;
}

// Sets `value` at parts[at..] under `node` (`where` is the path so far, for
// the sentences); returns how many options it set.
int assign(nlohmann::json& node, const std::vector<std::string>& parts, std::size_t at, const std::string& where,
           const nlohmann::json& value) {
  const std::string& part = parts[at];
  const std::string here = where.empty() ? part : where + "." + part;
  const bool last = at + 1 == parts.size();
  if (node.is_array()) {
    if (part == "*") {
      if (last) detail::fail("'", here, "' names whole entries of ", where, "; give one of their options after it.");
      // Every element that has the rest of the path; in a combined stage,
      // its features too.
      int set = 0;
      for (nlohmann::json& e : node) {
        if (e.is_object() && e.contains(parts[at + 1])) set += assign(e, parts, at + 1, here, value);
        if (e.is_object() && e.contains("features") && e["features"].is_array() && parts[at + 1] != "features")
          for (nlohmann::json& f : e["features"])
            if (f.is_object() && f.contains(parts[at + 1]) && !e.contains(parts[at + 1]))
              set += assign(f, parts, at + 1, here, value);
      }
      return set;
    }
    const std::optional<std::size_t> k = entry(node, part);
    if (!k)
      detail::fail("No option is at '", here, "': ", where, " has ", node.size(),
                   " entries, counted from 1 (or * for every one).");
    if (last) detail::fail("'", here, "' is a whole entry of ", where, "; give one of its options after it.");
    return assign(node[*k], parts, at + 1, here, value);
  }
  if (!node.is_object() || !node.contains(part))
    detail::fail("No option is at '", here, "'", node.is_object() ? "; the options there: " + keysOf(node) : "", ".");
  if (last) {
    // A pair of numbers (a grid, tiles, the valid range) is one option; a map
    // or a list of stages is a group of them.
    const nlohmann::json& old = node[part];
    if (old.is_object() || (old.is_array() && !old.empty() && old.front().is_object()))
      detail::fail("'", here, "' is a group of options; give one of them after it (", here, ".",
                   old.is_array() ? "1" : old.begin().key(), ", ...).");
    node[part] = value;
    return 1;
  }
  return assign(node[part], parts, at + 1, here, value);
}

// What the path names in a method's JSON, for the check after reading back.
const nlohmann::json* at(const nlohmann::json& node, const std::vector<std::string>& parts, std::size_t i) {
  if (i == parts.size()) return &node;
  if (node.is_array()) {
    const std::optional<std::size_t> k = entry(node, parts[i]);
    return k ? at(node[*k], parts, i + 1) : nullptr;
  }
  if (node.is_object() && node.contains(parts[i])) return at(node[parts[i]], parts, i + 1);
  return nullptr;
}

// The help of one struct's fields, under `prefix`.
template <class T>
void describe(std::vector<std::pair<std::string, std::string>>& out, const std::string& prefix, const T& o) {
  fields::Describer d(prefix);
  fields::of(d, o);
  for (auto& e : d.take()) out.push_back(std::move(e));
}

void describeStage(std::vector<std::pair<std::string, std::string>>& out, const std::string& prefix, const Stage& s) {
  if (const auto* c = std::get_if<CombinedServoOptions>(&s.options)) {
    describe(out, prefix, *c);
    for (std::size_t k = 0; k < c->features.size(); ++k)
      std::visit([&](const auto& f) { describe(out, prefix + "features." + std::to_string(k + 1) + ".", f); },
                 c->features[k]);
  } else {
    std::visit(
        [&](const auto& o) {
          if constexpr (!std::is_same_v<std::decay_t<decltype(o)>, CombinedServoOptions>) describe(out, prefix, o);
        },
        s.options);
  }
  describe(out, prefix, s.preprocessing);
  if (s.control) describe(out, prefix + "control.", *s.control);
}

}  // namespace

std::vector<OptionHelp> describeOptions(const Method& m) {
  std::vector<std::pair<std::string, std::string>> help;
  for (std::size_t i = 0; i < m.stages.size(); ++i)
    describeStage(help, "stages." + std::to_string(i + 1) + ".", m.stages[i]);
  describe(help, "control.", m.control);
  describe(help, "switch.", m.switch_rule);
  const nlohmann::json j = toJson(m);
  std::vector<OptionHelp> out;
  for (auto& [place, text] : help) {
    // A field toJson leaves out (the adaptive damping's bounds when it is
    // off) has no place to set.
    const nlohmann::json* v = at(j, split(place), 0);
    if (v) out.push_back({place, v->dump(), std::move(text)});
  }
  return out;
}

Method withOption(const Method& m, const std::string& path, const std::string& value) {
  if (path.empty()) detail::fail("An option's place must not be empty (e.g. control.lambda or stages.1.bins).");
  // No option takes more than a short list: a longer or deeper value is a
  // mistake, and refused before it is parsed.
  int depth = 0, deepest = 0;
  for (char c : value) {
    depth += c == '[' || c == '{' ? 1 : c == ']' || c == '}' ? -1 : 0;
    deepest = std::max(deepest, depth);
  }
  if (value.size() > 1000 || deepest > 4)
    detail::fail("The value for '", path, "' is ", value.size(), " characters nested ", deepest,
                 " deep; an option takes a number, a word, or a short list.");
  nlohmann::json j = toJson(m);
  // A value is JSON (12, true, [7, 5], "sobel"); a bare word is a word.
  nlohmann::json v = nlohmann::json::parse(value, nullptr, false);
  if (v.is_discarded()) v = value;
  const std::vector<std::string> parts = split(path);
  if (assign(j, parts, 0, "", v) == 0)
    detail::fail("No stage of the method has the option '", parts.back(), "' that '", path, "' sets.");
  Method out = methodFromJson(j);
  // A place the report writes from other options (a stage's name, a combined
  // stage's shared preprocessing repeated in its features) reads nothing back.
  if (path.find('*') == std::string::npos) {
    const nlohmann::json back = toJson(out);
    const nlohmann::json* got = at(back, parts, 0);
    if (!got || *got != v)
      detail::fail("'", path, "' is written from the method's other options and cannot be set itself",
                   got ? " (it reads back as " + got->dump() + ")" : "", ".");
  }
  return out;
}

}  // namespace histvs
