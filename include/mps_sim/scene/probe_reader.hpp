#pragma once
// Reading a scene's probes (the `probes` list).
#include <memory>

#include "mps_sim/core/world.hpp"
#include "mps_sim/effects/pipeline.hpp"
#include "mps_sim/scene/param_reader.hpp"
#include "mps_sim/sim/probes.hpp"

namespace mps {

// Probe types: max_coordinate, min_coordinate (material, axis), centroid (material),
// pressure_at (point; averaged over neighbours with the MPS weight), kinetic_energy (material
// optional), max_density_error, particle_count (material), max_displacement (material: the largest
// |x - x0| from the initial position), tool_wrench (tool), leaked_volume (the bleeding effect's
// total leaked volume; needs that effect), mean_velocity (material; one column per axis),
// aspect_ratio (material: sqrt of the largest over the smallest eigenvalue of the positions'
// covariance), bubble_air (the air particles in the bubble; needs the bubble effect), neck_area
// (material, tools [a, b]: the least cross-section of the fluid between the two tools, the thread's
// neck; see neck_area_probe).
std::unique_ptr<Probe> make_probe(const ParamReader& params, const World& world,
                                  const Pipeline& pipeline);

}  // namespace mps
