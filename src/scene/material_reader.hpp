#pragma once
// The scene's materials (`materials: {name: {...}}`), through their key table.
#include <vector>

#include "mps_sim/core/material.hpp"
#include "mps_sim/scene/param_reader.hpp"

namespace mps {

std::vector<Material> read_materials(const ParamReader& scene, int dimension);

}  // namespace mps
