#pragma once
// Scene descriptions from YAML (format: docs/scene-format.md, summarised in
// scene_loader.cpp). Errors are histvs::InvalidArgument with a message of the
// form "file:line:column: surfaces[2].size[0]: must be finite and positive,
// got -0.3." naming the file, the key and the bad value.
#include <string>

#include "histvs_sim/raycast/scene_description.hpp"

namespace histvs::sim {

// Reads a scene file. Relative texture and mesh paths in it are resolved
// against the file's directory; texture files must be images OpenCV reads.
SceneDescription loadSceneFile(const std::string& path);

// Parses scene text; `source` names it in messages and `base_dir` resolves
// relative paths.
SceneDescription parseScene(const std::string& text, const std::string& source, const std::string& base_dir);

}  // namespace histvs::sim
