#pragma once
// --set overrides: "dotted.key=value" (the value in YAML syntax) applied to the scene's YAML tree
// before it is read.
#include <yaml-cpp/yaml.h>

#include <string>

namespace mps {

// Applies "a.b[2].c=value" and returns the key in the dotted form errors use ("a.b[2].c"). A null
// value (~ or null) removes the key.
std::string apply_override(YAML::Node root, const std::string& file, const std::string& assignment);

}  // namespace mps
