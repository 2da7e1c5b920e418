// The viscoelastic effect's artificial stress (viscoelasticity artificial_stress, Monaghan's
// remedy for the tensile instability; effects/viscoelastic/viscoelastic_stress.hpp), on a 2D
// lattice block at rest holding a uniform polymer tension tau_xx = T with surface_traction:
//  - on the undisturbed lattice it exerts no force inside the block (its pair terms cancel over
//    a full neighbourhood, as the stress's own do);
//  - two interior neighbours along the tension moved to 0.6 l0 apart: without it the tension
//    pulls them together (the tensile instability), with eps = 0.3 they are pushed apart.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <vector>

#include "tensioned_polymer_block.hpp"

namespace mps {
namespace {

using test::kL0;
using test::kRho;
using test::kT;

Scene block(double artificial_stress) {
  return test::tensioned_polymer_block(
      std::string("surface_traction: symmetric, artificial_stress: ") +
      std::to_string(artificial_stress));
}

std::size_t nearest(const World& w, const Vec3& x) {
  const auto& p = w.particles.position;
  std::size_t best = 0;
  for (std::size_t i = 1; i < p.size(); ++i) {
    if ((p[i] - x).squaredNorm() < (p[best] - x).squaredNorm()) best = i;
  }
  return best;
}

TEST(ViscoelasticArtificialStress, ExertsNoForceInsideTheUndisturbedLattice) {
  Scene s = block(0.3);
  const auto acc = test::tension_acceleration(s);
  const auto& x = s.world->particles.position;
  const double re = s.world->re_gradient();
  int interior = 0;
  for (std::size_t i = 0; i < acc.size(); ++i) {
    const double to_surface = std::min({x[i].x(), 0.03 - x[i].x(), x[i].y(), 0.01 - x[i].y()});
    if (to_surface <= re + kL0) continue;
    EXPECT_LT(acc[i].norm(), 1e-6 * kT / (kRho * kL0)) << "interior particle " << i;
    ++interior;
    if (HasFailure()) break;
  }
  EXPECT_GT(interior, 50);
}

// (a_j - a_i) . x of the pair (i, j) of interior neighbours along x, moved to 0.6 l0 apart:
// negative when they are drawn together.
double pair_separation_rate(double artificial_stress) {
  Scene s = block(artificial_stress);
  World& w = *s.world;
  const std::size_t i = nearest(w, Vec3(0.0145, 0.0055, 0.0));
  const std::size_t j = nearest(w, Vec3(0.0155, 0.0055, 0.0));
  EXPECT_NEAR((w.particles.position[j] - w.particles.position[i]).norm(), kL0, 1e-9);
  w.particles.position[i].x() += 0.4 * kL0;
  const auto acc = test::tension_acceleration(s);
  return acc[j].x() - acc[i].x();
}

TEST(ViscoelasticArtificialStress, CloseTensilePairIsPushedApartInsteadOfDrawnTogether) {
  const double without = pair_separation_rate(0.0);
  const double with = pair_separation_rate(0.3);
  std::printf("pair separation acceleration: %.1f m/s^2 without, %.1f with eps = 0.3\n", without,
              with);
  EXPECT_LT(without, 0.0);
  EXPECT_GT(with, 0.0);
}

}  // namespace
}  // namespace mps
