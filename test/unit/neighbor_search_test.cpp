// The cell-grid neighbour search must find exactly the pairs a brute-force O(N^2) search finds.
// Exact set equality (no tolerance): both use the same distance function (Domain::displacement)
// and the same strict test |r_ij| < radius, and random points almost surely never sit at exactly
// the radius, so any difference is a bug in the grid (missed cells, wrapping, duplicates).
#include "mps_sim/mps/neighbor_search.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "mps_sim/core/domain.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

std::vector<Vec3> random_points(std::size_t n, const Domain& domain, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<Vec3> x(n, Vec3::Zero());
  for (auto& p : x) {
    for (int a = 0; a < domain.dimension; ++a) {
      std::uniform_real_distribution<double> u(domain.min[a], domain.max[a]);
      p[a] = u(rng);
    }
  }
  return x;
}

std::vector<std::vector<Index>> brute_force(const std::vector<Vec3>& x, const Domain& domain,
                                            double radius) {
  std::vector<std::vector<Index>> out(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    for (std::size_t j = 0; j < x.size(); ++j) {
      if (i != j && domain.displacement(x[i], x[j]).norm() < radius) {
        out[i].push_back(static_cast<Index>(j));
      }
    }
  }
  return out;
}

void expect_same_sets(const std::vector<Vec3>& x, const Domain& domain, double radius) {
  NeighborSearch grid;
  grid.build(x, domain, radius);
  const auto expected = brute_force(x, domain, radius);
  ASSERT_EQ(grid.size(), x.size());
  std::size_t pairs = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    std::vector<Index> found(grid.begin(i), grid.end(i));
    std::sort(found.begin(), found.end());
    ASSERT_EQ(found, expected[i]) << "particle " << i;
    pairs += expected[i].size();
  }
  EXPECT_EQ(grid.total_pairs(), pairs);
  EXPECT_GT(pairs, x.size());  // the case is not trivial: several neighbours per particle

  // cell_order() is a permutation of all particles.
  std::vector<Index> order = grid.cell_order();
  std::sort(order.begin(), order.end());
  for (std::size_t k = 0; k < order.size(); ++k) ASSERT_EQ(order[k], static_cast<Index>(k));
}

Domain box(int dimension, const Vec3& lo, const Vec3& hi) {
  Domain d;
  d.dimension = dimension;
  d.min = lo;
  d.max = hi;
  return d;
}

TEST(NeighborSearch, MatchesBruteForce2D) {
  const Domain d = box(2, Vec3(-0.3, 0.1, 0.0), Vec3(0.7, 0.65, 0.0));
  expect_same_sets(random_points(1500, d, 1), d, 0.062);
}

TEST(NeighborSearch, MatchesBruteForce3D) {
  const Domain d = box(3, Vec3(0.0, -0.2, 0.1), Vec3(0.4, 0.3, 0.35));
  expect_same_sets(random_points(2000, d, 2), d, 0.05);
}

// A lattice, as the scenes have, whose planes of particles fall on cell faces (the radius is 2.5
// spacings: every fifth plane): the search skips the cells beyond the radius from a particle,
// and a particle on a face must be found from both sides. No pair sits at the radius (lattice
// distances are the spacing times the root of an integer, never 2.5).
std::vector<Vec3> lattice(int dimension, const std::array<int, 3>& count, double spacing) {
  std::vector<Vec3> x;
  for (int k = 0; k < (dimension == 3 ? count[2] : 1); ++k) {
    for (int j = 0; j < count[1]; ++j) {
      for (int i = 0; i < count[0]; ++i) x.emplace_back(i * spacing, j * spacing, k * spacing);
    }
  }
  return x;
}

TEST(NeighborSearch, MatchesBruteForceOnLatticesWithParticlesOnCellFaces) {
  const Domain d2 = box(2, Vec3::Zero(), Vec3(2.0, 2.0, 0.0));
  expect_same_sets(lattice(2, {21, 17, 1}, 0.1), d2, 0.25);
  const Domain d3 = box(3, Vec3::Zero(), Vec3(2.0, 2.0, 2.0));
  expect_same_sets(lattice(3, {12, 9, 11}, 0.1), d3, 0.25);
}

TEST(NeighborSearch, RadiusLargerThanTheCloud) {
  // A single cell per axis: every pair is a neighbour.
  const Domain d = box(3, Vec3::Zero(), Vec3(0.1, 0.1, 0.1));
  expect_same_sets(random_points(60, d, 3), d, 1.0);
}

TEST(NeighborSearch, PeriodicAxis2D) {
  // The periodic length 1.0 is not a multiple of the radius (0.07): the cells are stretched.
  Domain d = box(2, Vec3(0.0, 0.0, 0.0), Vec3(1.0, 0.4, 0.0));
  d.periodic = {true, false, false};
  const auto x = random_points(1500, d, 4);
  expect_same_sets(x, d, 0.07);

  // The wrap really happens: some pair is close only through the periodic boundary.
  NeighborSearch grid;
  grid.build(x, d, 0.07);
  bool across = false;
  for (std::size_t i = 0; i < x.size() && !across; ++i) {
    for (const Index* j = grid.begin(i); j != grid.end(i); ++j) {
      if (std::abs(x[*j].x() - x[i].x()) > 0.5) across = true;
    }
  }
  EXPECT_TRUE(across);
}

TEST(NeighborSearch, PeriodicTwoAxes3D) {
  // Three cells on both periodic axes (x: 0.25 / 0.08, z: 0.3 / 0.08): the fewest the grid accepts.
  Domain d = box(3, Vec3(-0.1, 0.0, 0.0), Vec3(0.15, 0.3, 0.3));
  d.periodic = {true, false, true};
  expect_same_sets(random_points(1500, d, 5), d, 0.08);
}

// The build that keeps the pairs among fixed particles must give build()'s lists exactly, in the
// same order (phases sum over them), while the moving particles move (and widen the grid), after
// the storage is sorted by cell (follow_cell_order), and after a fixed particle moves.
void expect_same_lists_with_fixed_particles(Domain d, double radius, unsigned seed) {
  std::vector<Vec3> x = random_points(1200, d, seed);
  std::vector<std::uint8_t> fixed(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) fixed[i] = i % 3 != 0;
  std::mt19937 rng(seed);
  std::normal_distribution<double> step(0.0, 0.3 * radius);
  NeighborSearch kept, plain;
  std::size_t compared = 0;
  for (int round = 0; round < 6; ++round) {
    if (round == 2 || round == 4) {  // sort the storage by cell, as the stepper does
      kept.bin(x, d, radius);
      const std::vector<Index> order = kept.cell_order();
      std::vector<Vec3> x_sorted(x.size());
      std::vector<std::uint8_t> fixed_sorted(x.size());
      for (std::size_t k = 0; k < x.size(); ++k) {
        x_sorted[k] = x[order[k]];
        fixed_sorted[k] = fixed[order[k]];
      }
      x.swap(x_sorted);
      fixed.swap(fixed_sorted);
      kept.follow_cell_order();
    }
    if (round == 5) {  // a fixed particle moves: the kept pairs must be searched again
      for (std::size_t i = 0; i < x.size(); ++i) {
        if (fixed[i]) {
          x[i][0] += 0.5 * radius;
          break;
        }
      }
    }
    kept.build(x, d, radius, fixed);
    plain.build(x, d, radius);
    ASSERT_EQ(kept.total_pairs(), plain.total_pairs()) << "round " << round;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const std::vector<Index> a(kept.begin(i), kept.end(i)), b(plain.begin(i), plain.end(i));
      ASSERT_EQ(a, b) << "round " << round << ", particle " << i;
    }
    compared += plain.total_pairs();
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (fixed[i]) continue;
      for (int a = 0; a < d.dimension; ++a) x[i][a] += step(rng);
      d.wrap(x[i]);
    }
  }
  EXPECT_GT(compared, 6 * x.size());
}

TEST(NeighborSearch, KeptFixedPairsGiveTheSameListsInTheSameOrder) {
  expect_same_lists_with_fixed_particles(box(2, Vec3(-0.3, 0.1, 0.0), Vec3(0.7, 0.65, 0.0)), 0.07,
                                         11);
  expect_same_lists_with_fixed_particles(box(3, Vec3(0.0, -0.2, 0.1), Vec3(0.4, 0.3, 0.35)), 0.06,
                                         12);
  Domain periodic = box(3, Vec3(-0.1, 0.0, 0.0), Vec3(0.15, 0.3, 0.3));
  periodic.periodic = {true, false, true};
  expect_same_lists_with_fixed_particles(periodic, 0.08, 13);
}

TEST(NeighborSearch, RejectsTooShortPeriodicAxis) {
  Domain d = box(2, Vec3::Zero(), Vec3(0.2, 1.0, 0.0));
  d.periodic = {true, false, false};
  NeighborSearch grid;
  EXPECT_THROW(grid.build(random_points(10, d, 6), d, 0.1), std::invalid_argument);
}

TEST(NeighborSearch, StepperReusesListsOnlyWhileTheyHoldEveryInteractingPair) {
  // The stepper keeps its lists (pairs within re_max + skin when built) from step to step while
  // no particle has moved half the skin. Through a dam break's collapse (fast, splashing) every
  // pair within re_max must be in the lists at the end of every step, and the lists must have
  // been reused (fewer builds than steps), else the test proves nothing.
  Scene scene = load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/dam_break_2d.yaml",
                           EffectRegistry::builtin(), {"spacing=0.025"});
  const World& w = *scene.world;
  const double re_max = w.radii.largest() * w.spacing;
  const int steps = 120;
  for (int s = 0; s < steps; ++s) {
    scene.stepper->step();
    const NeighborSearch& lists = scene.stepper->neighbors();
    const auto want = brute_force(w.particles.position, w.domain, re_max);
    for (std::size_t i = 0; i < want.size(); ++i) {
      const std::vector<Index> have(lists.begin(static_cast<Index>(i)),
                                    lists.end(static_cast<Index>(i)));
      for (const Index j : want[i]) {
        ASSERT_NE(std::find(have.begin(), have.end(), j), have.end())
            << "step " << s << ": pair " << i << "-" << j << " missing";
      }
    }
  }
  std::printf("neighbour lists built %zu times in %d steps\n", scene.stepper->neighbor_builds(),
              steps);
  EXPECT_LT(scene.stepper->neighbor_builds(), static_cast<std::size_t>(steps));
}

}  // namespace
}  // namespace mps
