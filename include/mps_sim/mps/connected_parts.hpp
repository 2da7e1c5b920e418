#pragma once
// The connected parts of a set of particles: two members are connected when closer than a
// radius (within the neighbour lists); union-find with path halving. Used by the detectors
// that ask whether a body of fluid is still in one piece (thread_break, bubble).
#include <numeric>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/neighbor_search.hpp"

namespace mps {

class ConnectedParts {
 public:
  // Links every pair of particles that `member` selects and that lie closer than `radius`.
  template <typename Member>
  void build(const World& w, const NeighborSearch& neighbors, double radius, Member member) {
    const auto& p = w.particles;
    const auto n = static_cast<Index>(p.size());
    parent_.resize(n);
    std::iota(parent_.begin(), parent_.end(), 0);
    const double r2 = radius * radius;
    for (Index i = 0; i < n; ++i) {
      if (!member(i)) continue;
      for (const Index* jp = neighbors.begin(i); jp != neighbors.end(i); ++jp) {
        if (!member(*jp)) continue;
        if (w.domain.displacement(p.position[i], p.position[*jp]).squaredNorm() < r2) {
          const Index a = root(i), b = root(*jp);
          if (a != b) parent_[a] = b;
        }
      }
    }
  }
  // The representative of i's part (i itself for a particle that is not a member).
  Index root(Index i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }

 private:
  std::vector<Index> parent_;
};

}  // namespace mps
