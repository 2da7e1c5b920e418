#pragma once
// The simulated box: the scene's `domain` block, or one around the particles.
#include "mps_sim/core/world.hpp"
#include "mps_sim/effects/pipeline.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/sim/time_step.hpp"

namespace mps {

// The `domain` block (needed for periodic axes) into world.domain; false if the scene has none.
bool read_domain(const ParamReader& scene, World& w);
// Without a domain block: the particles' bounding box grown by three times its size on every side
// (room for splashes and jets that come back) and, against gravity, by the highest jet the speed
// bound allows (v^2 / 2g, at most ten times the size). A fluid particle beyond it has left the
// scene for good (fallen out of an open tank) and is removed with an event (see Stepper).
Domain automatic_domain(const World& w, const Pipeline& pipeline,
                        const StabilitySettings& stability);

}  // namespace mps
