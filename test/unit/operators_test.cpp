// The MPS operators (Eq. 19-21) on a full square / cubic lattice, at particles whose whole
// neighbourhood lies inside the lattice (farther than the largest radius from its edge).
//
// Why these answers are exact, not just consistent: around an interior particle the neighbours
// form the reference lattice itself, so with r_ij = l0 k (k integer vectors) and the sums
//   S1 = sum w r_ij / |r_ij|^2 = 0                     (odd in k: k and -k both present),
//   S2 = sum w r_ij r_ij^T / |r_ij|^2 = (n0 / d) I     (the lattice's 90-degree rotations make
//                                                        the diagonal equal, its reflections kill
//                                                        the off-diagonal; the trace is n0),
//   S4 = sum w r_ij r_ij^T = (lambda n0 / d) I         (the same symmetry; trace = lambda n0),
// the operators reduce to
//   gradient of a.x + c      = d/n0 S2 a                   = a     (any phi_ref: S1 = 0),
//   divergence of M x + c    = d/n0 tr(M S2)               = tr M,
//   Laplacian of x^T Q x     = 2d/(lambda n0) tr(Q S4) + 0 = 2 tr Q  (2d for x^2 + y^2 (+ z^2)),
// provided n0 and lambda are the engine's reference values for the same lattice and radius.
// The only error left is rounding: a few dozen terms of size |a| (gradient) or |x| l0 / lambda
// (Laplacian) with |x| / l0 ~ 20 here, i.e. ~1e-13 absolute; the tolerance 1e-9 is far below any
// real defect (a missing neighbour changes the result by ~1e-2 relative).
#include "mps_sim/mps/operators.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/neighbor_search.hpp"
#include "mps_sim/mps/reference_density.hpp"

namespace mps {
namespace {

constexpr double kTol = 1e-9;

// A full lattice of n^d fluid particles with spacing l0, offset from the origin so that the
// fields below are not symmetric about any particle.
struct Lattice {
  World world;
  NeighborSearch neighbors;
  std::vector<Index> interior;

  Lattice(int d, int n, double l0) {
    world.domain.dimension = d;
    world.spacing = l0;
    update_reference_density(world);
    world.materials.push_back(Material{"water", Behaviour::Fluid, 1000.0, 1e-6, Vec3::Zero()});
    const Vec3 origin(0.31, -0.73, d == 3 ? 0.17 : 0.0);
    const int nz = d == 3 ? n : 1;
    const double margin = world.radii.largest() * l0;
    for (int k = 0; k < nz; ++k) {
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          const Vec3 idx(i, j, k);
          const Index p = world.particles.add(origin + l0 * idx, ParticleKind::Fluid, 0);
          bool inside = true;
          for (int a = 0; a < d; ++a) {
            const double to_edge = l0 * std::min(idx[a], n - 1 - idx[a]);
            inside = inside && to_edge > margin;
          }
          if (inside) interior.push_back(p);
        }
      }
    }
    world.domain.min = origin;
    world.domain.max = origin + l0 * (n - 1) * Vec3(1, 1, d == 3 ? 1 : 0);
    // The list radius includes a skin, as in the stepper; the operators filter by their own radius.
    neighbors.build(world.particles.position, world.domain, (world.radii.largest() + 0.3) * l0);
  }
  MpsOperators ops() const { return MpsOperators(world, neighbors); }
  const std::vector<Vec3>& x() const { return world.particles.position; }
};

class OperatorsOnLattice : public ::testing::TestWithParam<int> {};

TEST_P(OperatorsOnLattice, NumberDensityIsN0) {
  const int d = GetParam();
  const Lattice lat(d, d == 2 ? 21 : 11, 0.05);
  const MpsOperators ops = lat.ops();
  ASSERT_FALSE(lat.interior.empty());
  for (Index i : lat.interior) {
    EXPECT_NEAR(ops.number_density(i, lat.world.re_number_density()),
                lat.world.reference.n0_number_density, kTol);
    EXPECT_NEAR(ops.number_density(i, lat.world.re_laplacian()), lat.world.reference.n0_laplacian,
                kTol);
  }
}

TEST_P(OperatorsOnLattice, GradientOfLinearFieldIsExact) {
  const int d = GetParam();
  const Lattice lat(d, d == 2 ? 21 : 11, 0.05);
  const MpsOperators ops = lat.ops();
  const Vec3 a(2.0, -3.0, d == 3 ? 0.5 : 0.0);
  std::vector<double> phi;
  for (const Vec3& x : lat.x()) phi.push_back(a.dot(x) + 7.0);
  for (Index i : lat.interior) {
    // The chapter's form (phi_ref = phi_i) and a shifted reference (as the minimum-pressure
    // form uses): the shift multiplies S1 = 0.
    for (double shift : {0.0, -0.4, 1.3}) {
      const Vec3 g = ops.gradient(i, phi, phi[i] + shift);
      EXPECT_NEAR((g - a).norm(), 0.0, kTol) << "particle " << i << " shift " << shift;
    }
  }
}

TEST_P(OperatorsOnLattice, DivergenceOfLinearFieldIsTrace) {
  const int d = GetParam();
  const Lattice lat(d, d == 2 ? 21 : 11, 0.05);
  const MpsOperators ops = lat.ops();
  Eigen::Matrix3d M;  // not symmetric: only the trace may survive
  M << 1.5, 4.0, -2.0, -1.0, 0.25, 3.0, 6.0, -5.0, -0.75;
  if (d == 2) {
    M.row(2).setZero();
    M.col(2).setZero();
  }
  const Vec3 c(0.3, -0.2, d == 3 ? 0.1 : 0.0);
  std::vector<Vec3> u;
  for (const Vec3& x : lat.x()) u.push_back(M * x + c);
  for (Index i : lat.interior) EXPECT_NEAR(ops.divergence(i, u), M.trace(), kTol);
}

TEST_P(OperatorsOnLattice, LaplacianOfQuadraticFieldIs2d) {
  const int d = GetParam();
  const Lattice lat(d, d == 2 ? 21 : 11, 0.05);
  const MpsOperators ops = lat.ops();
  std::vector<double> r2, linear, mixed;
  std::vector<Vec3> vec;
  for (const Vec3& x : lat.x()) {
    r2.push_back(x.squaredNorm());                              // lap = 2d
    linear.push_back(3.0 * x.x() - x.y() + 2);                  // lap = 0
    mixed.push_back(x.x() * x.y() + 2.0 * x.y() * x.y());       // lap = 4
    vec.push_back(Vec3(x.x() * x.x(), -x.squaredNorm(), 1.0));  // lap = (2, -2d, 0)
  }
  for (Index i : lat.interior) {
    EXPECT_NEAR(ops.laplacian(i, r2), 2.0 * d, kTol);
    EXPECT_NEAR(ops.laplacian(i, linear), 0.0, kTol);
    EXPECT_NEAR(ops.laplacian(i, mixed), 4.0, kTol);
    EXPECT_NEAR((ops.laplacian(i, vec) - Vec3(2.0, -2.0 * d, 0.0)).norm(), 0.0, kTol);
  }
}

TEST_P(OperatorsOnLattice, PredicateExcludesNeighbours) {
  // Excluding every neighbour leaves nothing to sum; excluding none changes nothing.
  const int d = GetParam();
  const Lattice lat(d, d == 2 ? 21 : 11, 0.05);
  const MpsOperators ops = lat.ops();
  std::vector<double> r2;
  for (const Vec3& x : lat.x()) r2.push_back(x.squaredNorm());
  const Index i = lat.interior.front();
  const auto none = [](Index) { return false; };
  EXPECT_EQ(ops.laplacian(i, r2, none), 0.0);
  EXPECT_EQ(ops.gradient(i, r2, r2[i], none), Vec3::Zero());
  EXPECT_EQ(ops.laplacian(i, r2, AllNeighbors{}), ops.laplacian(i, r2));
}

TEST(Operators, EdgeParticleIsNotExact) {
  // A control: at a corner the neighbourhood is a quarter of the lattice, the symmetry is gone and
  // the Laplacian of x^2 + y^2 is far from 4. This shows the interior checks above are not vacuous.
  const Lattice lat(2, 21, 0.05);
  std::vector<double> r2;
  for (const Vec3& x : lat.x()) r2.push_back(x.squaredNorm());
  EXPECT_GT(std::abs(lat.ops().laplacian(0, r2) - 4.0), 0.5);
}

INSTANTIATE_TEST_SUITE_P(Dimension, OperatorsOnLattice, ::testing::Values(2, 3),
                         [](const auto& info) { return std::to_string(info.param) + "D"; });

}  // namespace
}  // namespace mps
