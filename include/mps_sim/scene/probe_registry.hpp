#pragma once
// Maps the probe types of scene files (`probes: [{type: ..., ...}]`) to their keys and creators:
// one list, used to read a probe, to name the known types in an error and to write the scene
// reference.
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/effects/pipeline.hpp"
#include "mps_sim/scene/key_table.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/sim/probes.hpp"

namespace mps {

// The keys every probe reads through its table; the rest (material, axis, tool) its creator.
struct ProbeKeys {
  std::string name;  // the column name (default: the type)
  Vec3 point = Vec3::Zero();
};

class ProbeRegistry {
 public:
  using Creator =
      std::function<std::unique_ptr<Probe>(const ParamReader& params, const ProbeKeys& keys,
                                           const World& world, const Pipeline& pipeline)>;
  struct Entry {
    std::string type;
    KeyTable<ProbeKeys> keys;  // without `type`
    Creator creator;
  };

  void add(std::string type, KeyTable<ProbeKeys> keys, Creator creator);
  // The probe that `params` (one item of `probes`) describes.
  std::unique_ptr<Probe> create(const ParamReader& params, const World& world,
                                const Pipeline& pipeline) const;
  const std::vector<Entry>& entries() const { return entries_; }

  // Every probe this package ships.
  static ProbeRegistry builtin();

 private:
  std::vector<Entry> entries_;
};

}  // namespace mps
