#pragma once
// Maps effect names used in scene files to creators (SPlisHSPlasH-style). The pipeline holds only
// the effects the scene lists, in the registry's order (body forces first, then viscous stresses,
// surface forces, solids, contact, mass changes), whatever order the scene lists them in.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/effects/pipeline.hpp"
#include "mps_sim/scene/param_reader.hpp"

namespace mps {

class EffectRegistry {
 public:
  using Creator = std::function<std::unique_ptr<Effect>(const ParamReader& params, World& world)>;

  // rank: position in the pipeline (lower runs first).
  void add(const std::string& name, int rank, Creator creator);
  bool contains(const std::string& name) const { return entries_.count(name) > 0; }
  int rank(const std::string& name) const;
  std::vector<std::string> names() const;
  std::unique_ptr<Effect> create(const std::string& name, const ParamReader& params,
                                 World& world) const;

  // The registry with every effect this package ships.
  static EffectRegistry builtin();

 private:
  struct Entry {
    int rank;
    Creator creator;
  };
  std::map<std::string, Entry> entries_;
};

}  // namespace mps
