#include "histvs_sim/files/method_files.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "histvs/error.hpp"
#include "histvs/method_file.hpp"
#include "histvs/report.hpp"
#include "histvs_sim/files/atomic_file.hpp"

namespace histvs::sim {

namespace {

bool isYaml(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".yaml" || ext == ".yml";
}

// A plain YAML scalar as the JSON value it spells (true, 12, 1e-06, null, or
// a word); a quoted one is always a word.
nlohmann::json scalar(const YAML::Node& n) {
  const std::string& s = n.Scalar();
  if (n.Tag() == "!") return s;
  if (s == "true" || s == "True") return true;
  if (s == "false" || s == "False") return false;
  if (s == "null" || s == "~" || s.empty()) return nullptr;
  nlohmann::json number = nlohmann::json::parse(s, nullptr, false);
  if (!number.is_discarded() && number.is_number()) return number;
  return s;
}

nlohmann::json toJsonValue(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      nlohmann::json j = nlohmann::json::object();
      for (const auto& kv : n) j[kv.first.as<std::string>()] = toJsonValue(kv.second);
      return j;
    }
    case YAML::NodeType::Sequence: {
      nlohmann::json j = nlohmann::json::array();
      for (const auto& e : n) j.push_back(toJsonValue(e));
      return j;
    }
    case YAML::NodeType::Scalar:
      return scalar(n);
    default:
      return nullptr;
  }
}

void emit(YAML::Emitter& out, const nlohmann::json& j) {
  if (j.is_object()) {
    out << YAML::BeginMap;
    for (const auto& [k, v] : j.items()) {
      out << YAML::Key << k << YAML::Value;
      emit(out, v);
    }
    out << YAML::EndMap;
  } else if (j.is_array()) {
    // Short lists of numbers (a grid, the valid range) on one line.
    const bool numbers = std::all_of(j.begin(), j.end(), [](const nlohmann::json& e) { return e.is_number(); });
    out << (numbers ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
    for (const nlohmann::json& e : j) emit(out, e);
    out << YAML::EndSeq;
  } else if (j.is_string()) {
    out << YAML::DoubleQuoted << j.get<std::string>();
  } else if (j.is_null()) {
    out << YAML::Null;
  } else {
    out << j.dump();  // numbers and booleans as JSON spells them: the shortest text that reads back exactly
  }
}

}  // namespace

Method readMethodFile(const std::string& path) {
  if (!isYaml(path)) return loadMethodFile(path);
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    detail::fail("The method file '", path, "' cannot be read.");
  } catch (const YAML::Exception& e) {
    detail::fail("The method file '", path, "' is not YAML: line ", e.mark.line + 1, ", column ", e.mark.column + 1,
                 ": ", e.msg, ".");
  }
  return methodFromFile(toJsonValue(root), path);
}

std::string methodYaml(const Method& method) {
  YAML::Emitter out;
  emit(out, toJson(method));
  return std::string(out.c_str()) + "\n";
}

void writeMethodFile(const std::string& path, const Method& method) {
  writeFileAtomic(path, isYaml(path) ? methodYaml(method) : toJson(method).dump(2) + "\n");
}

}  // namespace histvs::sim
