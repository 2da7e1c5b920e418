#pragma once
// Maps effect names used in scene files to creators (SPlisHSPlasH-style). The pipeline holds only
// the effects the scene lists, in the registry's order (body forces first, then viscous stresses,
// surface forces, solids, contact, mass changes), whatever order the scene lists them in. Each
// entry carries its key table's rows for the scene reference.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/effects/pipeline.hpp"
#include "mps_sim/scene/key_table.hpp"
#include "mps_sim/scene/param_reader.hpp"

namespace mps {

class EffectRegistry {
 public:
  using Creator = std::function<std::unique_ptr<Effect>(const ParamReader& params, World& world)>;

  struct Entry {
    int rank;
    Creator creator;
    std::string help;
    std::vector<KeyDoc> keys;
  };

  // rank: position in the pipeline (lower runs first); help and keys: for the scene reference.
  void add(const std::string& name, int rank, Creator creator, std::string help = "",
           std::vector<KeyDoc> keys = {});
  // An effect whose keys are `keys` (its help and rows) and whose creator is `read`.
  template <class S>
  void add(const std::string& name, int rank, Creator read, const KeyTable<S>& keys) {
    add(name, rank, std::move(read), keys.help(), keys.docs());
  }
  bool contains(const std::string& name) const { return entries_.count(name) > 0; }
  int rank(const std::string& name) const;
  std::vector<std::string> names() const;
  std::unique_ptr<Effect> create(const std::string& name, const ParamReader& params,
                                 World& world) const;
  // Every entry, in pipeline order.
  std::vector<std::pair<std::string, const Entry*>> by_rank() const;

  // The registry with every effect this package ships.
  static EffectRegistry builtin();

 private:
  std::map<std::string, Entry> entries_;
};

}  // namespace mps
