// The viscoelastic effect's traction-free surface by pressure (viscoelasticity
// surface_traction: pressure, in effects/viscoelastic/viscoelastic_stress.hpp) on a 2D lattice
// block of polymer (30 x 10 mm, l0 = 1 mm) at rest:
//  - under a uniform tension tau_xx = T the stress itself exerts no force (the difference form),
//    and the surface pressure the effect prescribes is n.tau.n: T on the two ends (n = +-x), 0 on
//    the top and bottom (n = +-y);
//  - under a uniform isotropic stress tau = T I the prescribed surface pressure is T all round,
//    the pressure equation carries it inside (p = T: the total stress -p I + tau is 0), and after
//    one step of the full stepper the block is still at rest; with surface_traction: true (no
//    pressure to balance it) the same stress pulls the surface inward.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tensioned_polymer_block.hpp"

namespace mps {
namespace {

using test::kHeight;
using test::kL0;
using test::kT;
using test::kWidth;

// Distance of x from the block's nearest end (x) and nearest side (y), in l0.
double to_end(const Vec3& x) {
  return std::min(x.x(), kWidth - x.x()) / kL0;
}
double to_side(const Vec3& x) {
  return std::min(x.y(), kHeight - x.y()) / kL0;
}

TEST(ViscoelasticSurfacePressure, SurfacePressureIsTheNormalStress) {
  Scene s = test::tensioned_polymer_block("surface_traction: pressure");
  const auto acc = test::tension_acceleration(s);
  const auto& p = s.world->particles;
  const auto& surface = p.scalar_field(kPolymerSurfacePressure);
  int ends = 0, sides = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_LT(acc[i].norm(), 1e-9) << "particle " << i;
    const Vec3& x = p.position[i];
    if (to_end(x) < 1.0 && to_side(x) > 3.0) {  // an end particle, away from the corners
      EXPECT_NEAR(surface[i], kT, 1e-9 * kT) << "end particle " << i;
      ++ends;
    }
    if (to_side(x) < 1.0 && to_end(x) > 3.0) {
      EXPECT_NEAR(surface[i], 0.0, 1e-9 * kT) << "side particle " << i;
      ++sides;
    }
    if (HasFailure()) break;
  }
  EXPECT_GE(ends, 2 * 4);
  EXPECT_GE(sides, 2 * 24);
}

// Largest speed of the block after one step of the stepper under tau = T I.
double speed_after_a_step(const std::string& traction, double* interior_pressure) {
  // The pressure equation's compressibility term (0.45e-9 / dt^2 on the diagonal) would damp
  // the surface value's extension inside at this test's dt of 1e-6 s: off.
  Scene s = test::tensioned_polymer_block("surface_traction: " + traction,
                                          "pressure: {compressibility: 0.0}");
  auto& p = s.world->particles;
  for (const char* f : {"tau_xx", "tau_yy"}) {
    auto& tau = p.scalar_field(f);
    std::fill(tau.begin(), tau.end(), kT);
  }
  s.stepper->step();
  double umax = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    umax = std::max(umax, p.velocity[i].norm());
    const Vec3& x = p.position[i];
    if (interior_pressure != nullptr && to_end(x) > 4.5 && to_end(x) < 5.5 && to_side(x) > 4.0) {
      *interior_pressure = p.pressure[i];
    }
  }
  return umax;
}

TEST(ViscoelasticSurfacePressure, IsotropicStressIsBalancedByThePressure) {
  double interior = 0.0;
  const double balanced = speed_after_a_step("pressure", &interior);
  const double pulled = speed_after_a_step("true", nullptr);
  std::printf("max speed after a step: pressure %.3e, symmetric %.3e m/s; p inside %.2f Pa\n",
              balanced, pulled, interior);
  EXPECT_NEAR(interior, kT, 1e-3 * kT);
  EXPECT_GT(pulled, 1e-5);
  EXPECT_LT(balanced, 1e-3 * pulled);
}

}  // namespace
}  // namespace mps
