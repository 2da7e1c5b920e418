// Fickian particle shifting (particle_shifting.hpp) on a cubic block of 13^3 fluid particles:
//  - on the undisturbed lattice the interior does not move (grad C = 0 by symmetry), and the
//    block's surface particles do not move along the surface normal (tangential shift only; the
//    same block without the free-surface treatment pushes them out, by the cap 0.1 l0: the
//    surface would swell);
//  - a disturbed lattice is regularised: the spread of the nearest-neighbour distance falls;
//  - the Taylor step carries linear fields exactly (renormalised gradient): after the shift,
//    phi_i = a . x_i' + c and u_i = B x_i' + c for every interior particle.
#include "mps_sim/mps/particle_shifting.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/neighbor_search.hpp"
#include "mps_sim/mps/reference_density.hpp"

namespace mps {
namespace {

constexpr int kN = 13;
constexpr double kL0 = 0.01;

struct Block {
  World world;
  NeighborSearch neighbors;
  std::vector<Index> interior;  // farther than 3 l0 from every face
  std::vector<Index> top;       // the face z = max, not on an edge

  explicit Block(double disorder) {
    world.domain.dimension = 3;
    world.spacing = kL0;
    update_reference_density(world);
    world.materials.push_back(Material{"polymer", Behaviour::Fluid, 1000.0, 1e-3, Vec3::Zero()});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> jitter(-disorder * kL0, disorder * kL0);
    for (int k = 0; k < kN; ++k) {
      for (int j = 0; j < kN; ++j) {
        for (int i = 0; i < kN; ++i) {
          const int idx[3] = {i, j, k};
          Vec3 x = kL0 * Vec3(i, j, k);
          for (int a = 0; a < 3; ++a) x[a] += jitter(rng);
          const Index p = world.particles.add(x, ParticleKind::Fluid, 0);
          int to_edge = kN, faces = 0;
          for (int a = 0; a < 3; ++a) {
            to_edge = std::min({to_edge, idx[a], kN - 1 - idx[a]});
            faces += idx[a] == 0 || idx[a] == kN - 1;
          }
          world.particles.on_surface[p] = to_edge == 0;
          if (to_edge > 3) interior.push_back(p);
          if (k == kN - 1 && faces == 1) top.push_back(p);
        }
      }
    }
    world.domain.min = Vec3::Constant(-3 * kL0);
    world.domain.max = Vec3::Constant((kN + 2) * kL0);
    rebuild();
  }
  void rebuild() {
    neighbors.build(world.particles.position, world.domain, (world.radii.largest() + 0.3) * kL0);
  }
  const std::vector<Vec3>& x() const { return world.particles.position; }

  // Standard deviation of the nearest-neighbour distance over the interior, in l0.
  double nearest_distance_spread() const {
    double sum = 0.0, sum2 = 0.0;
    for (Index i : interior) {
      double nearest = 1e9;
      for (std::size_t j = 0; j < x().size(); ++j) {
        if (static_cast<Index>(j) != i) nearest = std::min(nearest, (x()[j] - x()[i]).norm());
      }
      sum += nearest / kL0;
      sum2 += (nearest / kL0) * (nearest / kL0);
    }
    const double m = sum / interior.size();
    return std::sqrt(std::max(0.0, sum2 / interior.size() - m * m));
  }
};

ShiftingSettings fickian(bool free_surface = true) {
  ShiftingSettings s;
  s.method = ShiftingSettings::Method::Fickian;
  s.free_surface = free_surface;
  s.fields = {"phi"};
  return s;
}

TEST(ParticleShifting, UniformLatticeInteriorStaysPut) {
  Block block(0.0);
  ParticleShifting shifting(fickian());
  const std::vector<Vec3> before = block.x();
  shifting.shift(block.world, block.neighbors);
  for (Index i : block.interior) {
    EXPECT_LT((block.x()[i] - before[i]).norm(), 1e-12 * kL0) << "particle " << i;
  }
}

TEST(ParticleShifting, SurfaceParticlesDoNotMoveAlongTheNormal) {
  Block block(0.0);
  ParticleShifting shifting(fickian(true));
  shifting.shift(block.world, block.neighbors);
  for (Index i : block.top) EXPECT_LT(std::abs(shifting.last_shift()[i].z()), 1e-12 * kL0);

  Block plain(0.0);  // without the free-surface treatment the top face is pushed out
  ParticleShifting outward(fickian(false));
  outward.shift(plain.world, plain.neighbors);
  for (Index i : plain.top) EXPECT_GT(outward.last_shift()[i].z(), 0.05 * kL0);
}

TEST(ParticleShifting, DisturbedLatticeIsRegularised) {
  Block block(0.2);
  ParticleShifting shifting(fickian());
  const double before = block.nearest_distance_spread();
  for (int step = 0; step < 10; ++step) {
    shifting.shift(block.world, block.neighbors);
    block.rebuild();
  }
  const double after = block.nearest_distance_spread();
  EXPECT_GT(before, 0.05);
  EXPECT_LT(after, 0.5 * before) << "spread of the nearest-neighbour distance " << before << " -> "
                                 << after << " l0";
}

TEST(ParticleShifting, TaylorStepCarriesLinearFieldsExactly) {
  Block block(0.2);
  const Vec3 a(2.0, -3.0, 0.5);
  Eigen::Matrix3d b;
  b << 1.5, 4.0, -2.0, -1.0, 0.25, 3.0, 6.0, -5.0, -0.75;
  const Vec3 c(0.3, -0.2, 0.1);
  auto& phi = block.world.particles.add_scalar_field("phi");
  auto& u = block.world.particles.velocity;
  for (std::size_t i = 0; i < phi.size(); ++i) {
    phi[i] = a.dot(block.x()[i]) + 7.0;
    u[i] = b * block.x()[i] + c;
  }
  ParticleShifting shifting(fickian());
  shifting.shift(block.world, block.neighbors);
  double moved = 0.0;
  for (Index i : block.interior) {
    const Vec3& x = block.x()[i];
    moved = std::max(moved, shifting.last_shift()[i].norm());
    EXPECT_NEAR(phi[i], a.dot(x) + 7.0, 1e-12) << "particle " << i;
    EXPECT_LT((u[i] - (b * x + c)).norm(), 1e-12) << "particle " << i;
  }
  EXPECT_GT(moved, 0.01 * kL0);  // the particles did move
}

}  // namespace
}  // namespace mps
