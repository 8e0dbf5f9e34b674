#pragma once
// A method as a file a user keeps: the JSON that reports write for it
// (toJson(Method), "method" in a run's summary.json) read back into a
// Method that runs the same. The fields come from one list per options
// struct (lib/src/option_fields.hpp), shared with toJson.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "histvs/method.hpp"

namespace histvs {

// Reads a method from its JSON: {"name", "stages": [...], "control",
// "switch"}. Each stage starts from Stage(kind)'s defaults and takes the
// options its JSON gives; "control" and "switch" likewise, so a file may
// give only what it changes. Throws InvalidArgument naming the first key
// no option has, or a value of the wrong type or out of range, with its
// place ("stage 2 (photometric), depth_edges: ...").
Method methodFromJson(const nlohmann::json& j);
// The same for one stage, and for a law.
Stage stageFromJson(const nlohmann::json& j);
ControlOptions controlFromJson(const nlohmann::json& j);

// The method with one option set, by its place in the method's JSON (what
// toJson writes and --dry-run prints): "control.lambda", "switch.patience",
// "stages.2.bins", "stages.1.features.2.bins" (stages and a combined stage's
// features counted from 1, as the sentences count them), or "stages.*.robust"
// for every stage, and every combined stage's feature, that has the option.
// The value is JSON (12, true, [7, 5], "sobel"), a bare word a word. Throws
// InvalidArgument naming the place when no option is there, when the place
// is written from other options (a stage's name), or with methodFromJson's
// sentence when the value does not fit.
Method withOption(const Method& m, const std::string& path, const std::string& value);

// One option of a method as withOption reaches it: its place, its value
// (JSON) and what it does (the schema's help text, lib/src/option_fields.hpp).
struct OptionHelp {
  std::string place;
  std::string value;
  std::string help;
};
// Every option the method's JSON holds, in the order toJson writes the
// stages and, within each, the order of its options struct's fields (the
// adaptive damping's bounds only when it is on, as toJson writes them).
std::vector<OptionHelp> describeOptions(const Method& m);

// Reads a JSON method file (a run's summary.json is accepted too: its
// "servo"/"method" or "method" entry is taken). Throws InvalidArgument
// naming the file.
Method loadMethodFile(const std::string& path);
// The same from a file's contents, parsed (from JSON, or from YAML by the
// simulator's readMethodFile); `path` names the file in the sentences.
Method methodFromFile(nlohmann::json contents, const std::string& path);

}  // namespace histvs
