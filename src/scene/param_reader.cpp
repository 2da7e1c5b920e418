#include "mps_sim/scene/param_reader.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace mps {

ParamReader::ParamReader(YAML::Node node, std::string file, std::string path,
                         std::shared_ptr<const std::set<std::string>> overridden)
    : node_(std::move(node)),
      file_(std::move(file)),
      path_(std::move(path)),
      overridden_(std::move(overridden)) {
  if (!node_.IsMap()) {
    throw SceneError(file_ + ":" + std::to_string(line()) + ": " +
                     (path_.empty() ? "scene" : path_) + ": expected a mapping of keys");
  }
}

int ParamReader::line() const {
  return node_.Mark().line + 1;
}

bool ParamReader::has(const std::string& key) const {
  return static_cast<bool>(node_[key]);
}

bool ParamReader::overridden(const std::string& dotted) const {
  if (!overridden_) return false;
  // The key itself, or a key inside a mapping or list given whole (--set 'output.surface={...}').
  return std::any_of(overridden_->begin(), overridden_->end(), [&](const std::string& o) {
    return dotted == o || dotted.rfind(o + ".", 0) == 0 || dotted.rfind(o + "[", 0) == 0;
  });
}

std::string ParamReader::where(const std::string& key) const {
  int ln = line();
  if (has(key)) ln = node_[key].Mark().line + 1;
  const std::string dotted = path_.empty() ? key : (key.empty() ? path_ : path_ + "." + key);
  // A value given with --set has no line in the file: say where it came from instead.
  if (overridden(dotted)) return file_ + " (--set): " + dotted;
  return file_ + (ln > 0 ? ":" + std::to_string(ln) : std::string(" (--set)")) + ": " + dotted;
}

void ParamReader::fail(const std::string& key, const std::string& what) const {
  throw SceneError(where(key) + ": " + what);
}

ParamReader ParamReader::also_allowing(std::string key) const {
  ParamReader r = *this;
  r.also_allowed_ = std::move(key);
  return r;
}

void ParamReader::expect_keys(std::initializer_list<const char*> allowed) const {
  expect_keys(std::vector<std::string>(allowed.begin(), allowed.end()));
}

void ParamReader::expect_keys(const std::vector<std::string>& allowed) const {
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      throw SceneError(file_ + ":" + std::to_string(kv.first.Mark().line + 1) + ": " +
                       (path_.empty() ? "scene" : path_) + ": keys must be words");
    }
    const auto key = kv.first.as<std::string>();
    const bool known =
        key == also_allowed_ || std::find(allowed.begin(), allowed.end(), key) != allowed.end();
    if (!known) {
      std::ostringstream list;
      for (const auto& a : allowed) list << (list.tellp() > 0 ? ", " : "") << a;
      const int ln = kv.first.Mark().line + 1;
      const std::string dotted = path_.empty() ? key : path_ + "." + key;
      throw SceneError(
          file_ +
          (ln > 0 && !overridden(dotted) ? ":" + std::to_string(ln) : std::string(" (--set)")) +
          ": " + dotted + ": unknown key (expected one of: " + list.str() + ")");
    }
  }
}

YAML::Node ParamReader::at(const std::string& key) const {
  const YAML::Node n = node_[key];
  if (!n) fail(key, "missing required key");
  return n;
}

double ParamReader::number(const std::string& key) const {
  const YAML::Node n = at(key);
  double v = 0.0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(key, "expected a number");
  }
  if (!std::isfinite(v)) fail(key, "must be finite");
  return v;
}

double ParamReader::number(const std::string& key, double fallback) const {
  return has(key) ? number(key) : fallback;
}

int ParamReader::integer(const std::string& key, int fallback) const {
  if (!has(key)) return fallback;
  try {
    return node_[key].as<int>();
  } catch (const YAML::Exception&) {
    fail(key, "expected an integer");
  }
}

bool ParamReader::flag(const std::string& key, bool fallback) const {
  if (!has(key)) return fallback;
  try {
    return node_[key].as<bool>();
  } catch (const YAML::Exception&) {
    fail(key, "expected true or false");
  }
}

std::string ParamReader::text(const std::string& key) const {
  const YAML::Node n = at(key);
  if (!n.IsScalar()) fail(key, "expected a word");
  return n.as<std::string>();
}

std::string ParamReader::text(const std::string& key, const std::string& fallback) const {
  return has(key) ? text(key) : fallback;
}

Vec3 ParamReader::vector(const std::string& key, int dimension) const {
  const YAML::Node n = at(key);
  if (!n.IsSequence() || static_cast<int>(n.size()) != dimension) {
    fail(key, "expected a list of " + std::to_string(dimension) + " numbers");
  }
  Vec3 v = Vec3::Zero();
  for (int a = 0; a < dimension; ++a) {
    try {
      v[a] = n[a].as<double>();
    } catch (const YAML::Exception&) {
      fail(key, "expected a list of " + std::to_string(dimension) + " numbers");
    }
    if (!std::isfinite(v[a])) fail(key, "must be finite");
  }
  return v;
}

Vec3 ParamReader::vector(const std::string& key, int dimension, const Vec3& fallback) const {
  return has(key) ? vector(key, dimension) : fallback;
}

double ParamReader::positive(const std::string& key) const {
  const double v = number(key);
  if (!(v > 0.0)) fail(key, "must be > 0 (got " + node_[key].as<std::string>() + ")");
  return v;
}

double ParamReader::positive(const std::string& key, double fallback) const {
  return has(key) ? positive(key) : fallback;
}

ParamReader ParamReader::child(const std::string& key) const {
  const YAML::Node n = at(key);
  if (!n.IsMap()) fail(key, "expected a mapping of keys");
  return ParamReader(n, file_, path_.empty() ? key : path_ + "." + key, overridden_);
}

std::vector<ParamReader> ParamReader::sequence(const std::string& key) const {
  std::vector<ParamReader> out;
  if (!has(key)) return out;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail(key, "expected a list");
  for (std::size_t k = 0; k < n.size(); ++k) {
    const std::string p = (path_.empty() ? key : path_ + "." + key) + "[" + std::to_string(k) + "]";
    if (!n[k].IsMap()) {
      throw SceneError(file_ + ":" + std::to_string(n[k].Mark().line + 1) + ": " + p +
                       ": expected a mapping of keys");
    }
    out.emplace_back(n[k], file_, p, overridden_);
  }
  return out;
}

std::vector<std::string> ParamReader::names(const std::string& key) const {
  std::vector<std::string> out;
  if (!has(key)) return out;
  const YAML::Node n = node_[key];
  if (!n.IsSequence()) fail(key, "expected a list of names such as [a, b]");
  for (const auto& item : n) {
    if (!item.IsScalar()) fail(key, "expected a list of names such as [a, b]");
    out.push_back(item.as<std::string>());
  }
  return out;
}

}  // namespace mps
