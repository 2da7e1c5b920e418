#pragma once
// The no-slip mirror of wall and tool particles (Morris, Fox & Zhu 1997): a wall neighbour j at
// depth d_j behind the wall surface takes, as seen from a fluid particle i at distance d_i in
// front of it, the velocity u_w - (d_j / d_i)(u_i - u_w), the linear extrapolation of i's velocity
// through the wall surface where the fluid moves with the wall (u_w: j's prescribed velocity).
// A wall particle's own velocity u_w puts the no-slip condition on the particle, half a layer
// behind the surface; the mirror puts it on the surface, and a velocity that is linear across the
// wall (a shear flow) is then seen exactly by every operator that sums over the neighbours.
#include <algorithm>
#include <limits>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/neighbor_search.hpp"

namespace mps {

// d_i: i's distance to the wall surface, min over its wall, tool and solid neighbours j of
// |r_ij| - d_j (depth: the kWallDistance field), at least l0 / 2 (the closest a lattice particle
// sits to a wall, which keeps the ratio d_j / d_i bounded); infinite without such a neighbour.
inline double distance_to_wall(const World& w, const NeighborSearch& neighbors, Index i,
                               const std::vector<double>& depth) {
  const auto& p = w.particles;
  double di = std::numeric_limits<double>::infinity();
  for (const Index* jp = neighbors.begin(i); jp != neighbors.end(i); ++jp) {
    if (moves_freely(p.kind[*jp])) continue;
    di = std::min(di, w.domain.displacement(p.position[i], p.position[*jp]).norm() - depth[*jp]);
  }
  return std::max(di, 0.5 * w.spacing);
}

// The mirrored velocity of wall neighbour j (velocity u_w, depth d_j) seen from i (velocity u_i,
// distance d_i to the wall); the ratio d_j / d_i is capped at largest_ratio.
inline Vec3 mirrored_velocity(const Vec3& ui, const Vec3& uw, double dj, double di,
                              double largest_ratio) {
  return uw - std::min(dj / di, largest_ratio) * (ui - uw);
}

}  // namespace mps
