#include "mps_sim/scene/material_keys.hpp"

namespace mps {

Index material_of_behaviour(const ParamReader& params, const World& world, const std::string& key,
                            const std::string& name, Behaviour behaviour) {
  const Index k = world.material_index(name);
  if (k < 0) params.fail(key, "unknown material '" + name + "'");
  if (world.materials[k].behaviour != behaviour) {
    const std::string b = behaviour_name(behaviour);
    const bool vowel = b.find_first_of("aeiou") == 0;
    params.fail(key, "material '" + name + "' is not " + (vowel ? "an " : "a ") + b);
  }
  return k;
}

Index fluid_named_by(const ParamReader& params, const World& world, const std::string& key) {
  return material_of_behaviour(params, world, key, params.text(key), Behaviour::Fluid);
}

std::vector<char> listed_fluids(const ParamReader& params, const World& world,
                                const std::string& key) {
  const auto names = params.names(key);
  std::vector<char> listed(world.materials.size(), 0);
  for (std::size_t k = 0; k < world.materials.size(); ++k) {
    listed[k] = names.empty() && world.materials[k].behaviour == Behaviour::Fluid;
  }
  for (const auto& n : names) {
    listed[material_of_behaviour(params, world, key, n, Behaviour::Fluid)] = 1;
  }
  return listed;
}

std::array<int, 2> tool_pair_named_by(const ParamReader& params, const World& world,
                                      const std::string& key) {
  const auto tools = params.names(key);
  if (tools.size() != 2) params.fail(key, "expected the two tools that hold the thread");
  std::array<int, 2> index{};
  for (int k = 0; k < 2; ++k) {
    index[k] = world.tools.find(tools[k]);
    if (index[k] < 0) params.fail(key, "unknown tool '" + tools[k] + "'");
  }
  return index;
}

}  // namespace mps
