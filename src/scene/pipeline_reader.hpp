#pragma once
// The scene's `effects` list: only the listed (and active) effects are constructed, in the
// registry's order whatever the list's.
#include "mps_sim/core/world.hpp"
#include "mps_sim/effects/pipeline.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/param_reader.hpp"

namespace mps {

Pipeline read_pipeline(const ParamReader& scene, const EffectRegistry& registry, World& w);

}  // namespace mps
