#pragma once
// The scene's `output` block and its display surfaces (`output.surface`).
#include <vector>

#include "mps_sim/core/material.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {

OutputSettings read_output(const ParamReader& scene, const std::vector<Material>& materials);

}  // namespace mps
