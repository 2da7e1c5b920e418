#include "mps_sim/mps/pair_distances.hpp"

namespace mps {

void PairDistances::compute(const std::vector<Vec3>& position, const Domain& domain,
                            const NeighborSearch& neighbors) {
  neighbors_ = &neighbors;
  // An eighth more room than needed, so that lists growing by a few pairs from step to step do
  // not reallocate each time, nor double the largest array of the step as resize would.
  const std::size_t pairs = neighbors.total_pairs();
  if (distance_.capacity() < pairs) distance_.reserve(pairs + pairs / 8);
  distance_.resize(pairs);
  const auto n = static_cast<Index>(neighbors.size());
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    double* r = distance_.data() + neighbors.first(i);
    for (const Index* j = neighbors.begin(i); j != neighbors.end(i); ++j, ++r) {
      *r = domain.displacement(position[i], position[*j]).norm();
    }
  }
}

}  // namespace mps
