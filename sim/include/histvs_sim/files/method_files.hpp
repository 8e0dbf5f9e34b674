#pragma once
// Method files in JSON or in YAML, chosen by the file's extension (.yaml or
// .yml: YAML; anything else: JSON). Both hold the keys histvs/method_file.hpp
// reads, so a method written as YAML reads back into the method that wrote
// it, and a YAML file may give only what it changes, as a JSON one may.
#include <string>

#include "histvs/method.hpp"

namespace histvs::sim {

// The method the file holds (a method, a run's summary.json or a dry run's
// output); throws InvalidArgument naming the file, and for YAML the line.
Method readMethodFile(const std::string& path);
// Writes the method's JSON (toJson) as JSON or YAML, atomically.
void writeMethodFile(const std::string& path, const Method& method);
// The method's JSON as a YAML document.
std::string methodYaml(const Method& method);

}  // namespace histvs::sim
