#pragma once
// Reference particle number density n0 and the Laplacian's lambda (Eq. 18, 22), taken from a full
// square (2D) or cubic (3D) lattice at the scene's spacing, as the chapter and Koshizuka (2005) do.

#include "mps_sim/core/kernel_radii.hpp"

namespace mps {

struct World;

ReferenceDensity reference_density(int dimension, double spacing, const KernelRadii& radii);

// Recomputes world.reference (n0, lambda) from the lattice (after spacing or radii change).
void update_reference_density(World& world);

// K0 = sum_j K(r_ij) of the smooth weight (kernel.hpp) of radius re over a full lattice, the
// particle itself left out: the value a smoothed field of a full neighbourhood is normalised by.
double smooth_weight_lattice_sum(int dimension, double spacing, double re);

}  // namespace mps
