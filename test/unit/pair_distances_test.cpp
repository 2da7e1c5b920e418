// PairDistances must hold, entry for entry in the lists' order, exactly the distance the
// operators take themselves, Domain::displacement(x_i, x_j).norm() (the shared value replaces
// theirs, so any difference, even in the last bit, would change the results), at the positions
// it was given rather than those the lists were built at, and across a periodic boundary.
#include "mps_sim/mps/pair_distances.hpp"

#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "mps_sim/core/domain.hpp"
#include "mps_sim/mps/neighbor_search.hpp"

namespace mps {
namespace {

TEST(PairDistances, AreTheDistancesOfTheListedPairsAtTheGivenPositions) {
  Domain d;
  d.dimension = 3;
  d.min = Vec3(0.0, 0.0, 0.0);
  d.max = Vec3(0.4, 0.3, 0.3);
  d.periodic = {true, false, false};
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Vec3> x(1500);
  for (auto& p : x) p = d.min + (d.max - d.min).cwiseProduct(Vec3(u(rng), u(rng), u(rng)));
  NeighborSearch lists;
  lists.build(x, d, 0.05);

  // The particles move a little after the lists are built (as they do between rebuilds).
  std::normal_distribution<double> jitter(0.0, 0.003);
  for (auto& p : x) {
    p += Vec3(jitter(rng), jitter(rng), jitter(rng));
    d.wrap(p);
  }
  PairDistances distances;
  distances.compute(x, d, lists);

  bool across = false;
  for (Index i = 0; i < static_cast<Index>(x.size()); ++i) {
    const double* r = distances.begin(i);
    for (const Index* j = lists.begin(i); j != lists.end(i); ++j, ++r) {
      ASSERT_EQ(*r, d.displacement(x[i], x[*j]).norm()) << "pair " << i << ", " << *j;
      across = across || std::abs(x[*j].x() - x[i].x()) > 0.2;
    }
  }
  EXPECT_GT(lists.total_pairs(), x.size());
  EXPECT_TRUE(across);  // some pair is close only through the periodic boundary
}

}  // namespace
}  // namespace mps
