#include "overrides.hpp"

#include <algorithm>
#include <cctype>
#include <vector>

#include "mps_sim/scene/scene_error.hpp"

namespace mps {

std::string apply_override(YAML::Node root, const std::string& file,
                           const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw SceneError(file + ": --set " + assignment + ": expected key=value");
  }
  const std::string path = assignment.substr(0, eq);
  YAML::Node value;
  try {
    value = YAML::Load(assignment.substr(eq + 1));
  } catch (const YAML::Exception& e) {
    throw SceneError(file + ": --set " + path + ": bad value: " + e.msg);
  }
  std::vector<std::string> parts;
  std::string part;
  for (char c : path) {
    if (c == '.' || c == '[' || c == ']') {
      if (!part.empty()) parts.push_back(part);
      part.clear();
    } else {
      part += c;
    }
  }
  if (!part.empty()) parts.push_back(part);
  if (parts.empty()) throw SceneError(file + ": --set " + assignment + ": expected key=value");
  // A list is indexed by a number, and only maps and lists have items.
  const auto index_in = [&](const YAML::Node& list, const std::string& item) {
    if (item.empty() || item.size() > 9 || !std::all_of(item.begin(), item.end(), ::isdigit)) {
      throw SceneError(file + ": --set " + path + ": '" + item +
                       "' is not an item number, and the node there is a list");
    }
    const std::size_t idx = std::stoul(item);
    if (idx >= list.size()) throw SceneError(file + ": --set " + path + ": no item " + item);
    return idx;
  };
  const auto check_container = [&](const YAML::Node& node, const std::string& item) {
    if (node.IsScalar()) {
      throw SceneError(file + ": --set " + path + ": '" + item + "' is inside a value, not a map");
    }
  };
  // yaml-cpp nodes are handles: walk down by reassigning, then assign the leaf.
  std::vector<YAML::Node> chain{root};
  for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
    YAML::Node cur = chain.back();
    check_container(cur, parts[k]);
    YAML::Node next;
    if (cur.IsSequence()) {
      next = cur[index_in(cur, parts[k])];
    } else {
      if (!cur[parts[k]])
        cur[parts[k]] = YAML::Node(YAML::NodeType::Map);  // e.g. --set collision.enabled=false
      next = cur[parts[k]];
    }
    chain.push_back(next);
  }
  YAML::Node parent = chain.back();
  check_container(parent, parts.back());
  if (parent.IsSequence()) {
    parent[index_in(parent, parts.back())] = value;
  } else if (value.IsNull()) {
    parent.remove(parts.back());  // key=~ (or null): the key is left out, as if not written
  } else {
    parent[parts.back()] = value;
  }
  std::string dotted;
  for (const auto& part : parts) {
    const bool index = !part.empty() && std::all_of(part.begin(), part.end(), ::isdigit);
    dotted += index ? "[" + part + "]" : (dotted.empty() ? part : "." + part);
  }
  return dotted;
}

}  // namespace mps
