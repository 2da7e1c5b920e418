#pragma once
// Reads one YAML mapping of a scene with checked types and ranges. Every error names the file,
// the line and the dotted key path, so a user can go straight to the mistake.
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "mps_sim/core/types.hpp"
#include "mps_sim/scene/scene_error.hpp"

namespace mps {

class ParamReader {
 public:
  // overridden: dotted keys set on the command line (--set), named as such in errors.
  ParamReader(YAML::Node node, std::string file, std::string path,
              std::shared_ptr<const std::set<std::string>> overridden = nullptr);

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  int line() const;  // 1-based line of this mapping
  bool has(const std::string& key) const;
  const YAML::Node& node() const { return node_; }

  // Fails on any key not in the list (a misspelt key is never silently ignored).
  void expect_keys(std::initializer_list<const char*> allowed) const;
  void expect_keys(const std::vector<std::string>& allowed) const;
  // This reader, with `key` also allowed by expect_keys (a key its caller has read, such as an
  // effect's `active`).
  ParamReader also_allowing(std::string key) const;

  double number(const std::string& key) const;                   // required
  double number(const std::string& key, double fallback) const;  // optional
  int integer(const std::string& key, int fallback) const;
  bool flag(const std::string& key, bool fallback) const;
  std::string text(const std::string& key) const;
  std::string text(const std::string& key, const std::string& fallback) const;
  // A vector of `dimension` numbers (z = 0 in 2D).
  Vec3 vector(const std::string& key, int dimension) const;
  Vec3 vector(const std::string& key, int dimension, const Vec3& fallback) const;

  // Range checks that throw with context.
  double positive(const std::string& key) const;
  double positive(const std::string& key, double fallback) const;

  ParamReader child(const std::string& key) const;                  // required mapping
  std::vector<ParamReader> sequence(const std::string& key) const;  // optional list of mappings
  std::vector<std::string> names(const std::string& key) const;     // optional list of names

  [[noreturn]] void fail(const std::string& key, const std::string& what) const;
  std::string where(const std::string& key) const;  // "file:line: path.key"

 private:
  YAML::Node at(const std::string& key) const;
  bool overridden(const std::string& dotted) const;  // set by --set (itself or a mapping above)
  YAML::Node node_;
  std::string file_;
  std::string path_;
  std::shared_ptr<const std::set<std::string>> overridden_;
  std::string also_allowed_;
};

}  // namespace mps
