#pragma once
// Reading an effect's material keys, with the one-line errors every effect gives: "unknown
// material 'x'" and "material 'x' is not a fluid" (or another behaviour), naming the key; and
// the pair of tools that holds a thread ("unknown tool 'x'").
#include <array>
#include <string>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/scene/param_reader.hpp"

namespace mps {

// The material called `name` (the value of `key`), which must have behaviour `behaviour`.
Index material_of_behaviour(const ParamReader& params, const World& world, const std::string& key,
                            const std::string& name, Behaviour behaviour);
// The fluid that `key` names.
Index fluid_named_by(const ParamReader& params, const World& world, const std::string& key);
// Per material, 1 for the fluids listed under `key`; every fluid if the key is absent.
std::vector<char> listed_fluids(const ParamReader& params, const World& world,
                                const std::string& key);
// The indices of the two tools that `key` lists (the thread_break effect, the neck_area probe).
std::array<int, 2> tool_pair_named_by(const ParamReader& params, const World& world,
                                      const std::string& key);

}  // namespace mps
