#pragma once
// A method as a file a user keeps: the JSON that reports write for it
// (toJson(Method), "method" in a run's summary.json) read back into a
// Method that runs the same. The fields come from one list per options
// struct (lib/src/option_fields.hpp), shared with toJson.
#include <nlohmann/json.hpp>
#include <string>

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

// Reads a JSON method file (a run's summary.json is accepted too: its
// "servo"/"method" or "method" entry is taken). Throws InvalidArgument
// naming the file.
Method loadMethodFile(const std::string& path);

}  // namespace histvs
