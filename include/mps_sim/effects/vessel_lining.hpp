#pragma once
// The lining of a vessel: the wall particles that face the blood at the start (within re of
// blood), and of any fixed walls `closed_by` that close the lumen (a tube's end clamps), each with
// its reference outward normal N_i ~ sum_b w(|X_ib|) X_ib / |X_ib| (away from the blood), stored in
// the particle field kNormal so that it follows reordering.
// Carried with the deformation as an area vector by Nanson's formula, s_i = J_i F_i^-T N_i, F_i
// the wall's local deformation gradient by least squares over its reference neighbours (wall
// particles j with |X_ij| < re): F_i = (sum_j w x_ij X_ij^T)(sum_j w X_ij X_ij^T)^-1. Lining
// particles that lost more than half their bonds (`damage` > 0.5: the debris of a cut) are no
// longer wall and drop out, which is what opens the lining at a breach.
// Shared by the bleeding detector (its winding number) and the lining's no-penetration condition.
#include <vector>

#include "mps_sim/mps/neighbor_search.hpp"
#include "mps_sim/core/world.hpp"

namespace mps {

class VesselLining {
 public:
  static constexpr const char* kNormal = "wall_normal";  // reference outward normal N (0: none)

  // Finds the lining on the initial configuration (field kInitialPosition).
  VesselLining(World& world, Index blood, Index wall, std::vector<Index> closed_by);

  Index blood() const { return blood_; }
  // The lining's area vectors s_i now (zero off the lining, and for loose wall with damage above
  // max_damage); area is resized to the particle count.
  void area_vectors(const World& world, const NeighborSearch& neighbors, double max_damage,
                    std::vector<Vec3>& area) const;

 private:
  Index blood_, wall_;
  std::vector<Index> closed_by_;
};

}  // namespace mps
