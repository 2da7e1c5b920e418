#pragma once
// The distance |r_ij| of every pair in the step's neighbour lists, at one set of positions (the
// temporary positions x* of the pressure projection), so that the phases which weigh the same
// pairs there (the number density, Eq. 18, and the PPE's Laplacian, Eq. 21) take one root per
// pair between them instead of one each.
#include <vector>

#include "mps_sim/core/domain.hpp"
#include "mps_sim/core/types.hpp"
#include "mps_sim/mps/neighbor_search.hpp"

namespace mps {

class PairDistances {
 public:
  // |r_ij| for every listed pair at these positions. OpenMP over particles; the storage keeps its
  // capacity from step to step.
  void compute(const std::vector<Vec3>& position, const Domain& domain,
               const NeighborSearch& neighbors);

  // The distances of i's neighbours, in the order of NeighborSearch::begin(i)..end(i).
  const double* begin(Index i) const { return distance_.data() + neighbors_->first(i); }

 private:
  const NeighborSearch* neighbors_ = nullptr;
  std::vector<double> distance_;
};

}  // namespace mps
