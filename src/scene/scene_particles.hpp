#pragma once
// The bodies and tools of a scene on the particle lattice: every body's and tool's keys are read
// first (so that each geometry file is converted once, for all its users), and the estimated
// memory is checked against the limit before anything is built.
#include "mps_sim/core/world.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {

// Adds the particles of `bodies` and `tools`; neighbor_skin: the neighbour lists' (l0).
void add_bodies_and_tools(const ParamReader& scene, World& w, double neighbor_skin,
                          const LoadOptions& options);

}  // namespace mps
