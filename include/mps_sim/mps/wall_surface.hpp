#pragma once
// The surface of the fixed walls, found once on the walls' own particles: which way is into the
// wall at each wall particle that faces the fluid. A wall is a lattice, and in 3D the holes of its
// first layer (half-diagonal 0.71 l0) are wider than the particle collision's 0.5 l0, so the
// pressure equation and the collision alone let a fast particle driven into a corner slip between
// two wall particles. With the surface known, the no-penetration condition (NoPenetration) holds
// the fluid in front of it as a plane, hole or not.
//
// A surface particle is a wall particle (kind Wall, of a fixed_wall material) less than l0 behind
// the wall's face (the field kWallDistance: l0/2 on a flat wall's first layer, l0/sqrt(2) at an
// edge, l0 sqrt(3)/2 at a vertex). Its normal points into the wall, along the weighted sum of the
// directions to the wall and dummy particles of the fixed walls within re,
//   n_i ~ sum_j w(|x_ij|) x_ij / |x_ij|,  x_ij = x_j - x_i:
// the first layer's own neighbours cancel and the layers behind it give the direction; at an edge
// or a corner it is the diagonal of the walls that meet there.
#include <vector>

#include "mps_sim/core/world.hpp"

namespace mps {

// Field of every particle: the unit normal into the wall at a fixed wall's surface particle, zero
// elsewhere (a particle field, so that it follows reordering).
inline constexpr const char* kWallSurfaceNormal = "wall_surface_normal";

// Adds (or overwrites) the field kWallSurfaceNormal for the surface particles of the materials
// flagged in `walls` (indexed by material, fixed_wall materials); the world's positions are the
// walls' positions (fixed walls do not move).
void add_wall_surface_normals(World& world, const std::vector<char>& walls);

}  // namespace mps
