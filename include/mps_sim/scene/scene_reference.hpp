#pragma once
// The scene reference (docs/scene-reference.md), written from the key tables: every key of a
// scene file with its type, default, unit, range and meaning. `mps_run --scene-reference`
// prints it; the CTest unit_scene_reference fails when the page in docs/ differs.
#include <ostream>

#include "mps_sim/scene/effect_registry.hpp"

namespace mps {

void write_scene_reference(std::ostream& out, const EffectRegistry& effects);

}  // namespace mps
