// The viscoelastic effect's traction-free surface by pressure (viscoelasticity
// surface_traction: pressure, in effects/viscoelastic/viscoelastic_stress.hpp) on a 2D lattice
// block of polymer (30 x 10 mm, l0 = 1 mm) at rest:
//  - under a uniform tension tau_xx = T the stress itself exerts no force (the difference form),
//    and the surface pressure the effect prescribes is n.tau.n: T on the two ends (n = +-x), 0 on
//    the top and bottom (n = +-y);
//  - under a uniform isotropic stress tau = T I the prescribed surface pressure is T all round,
//    the pressure equation carries it inside (p = T: the total stress -p I + tau is 0), and after
//    one step of the full stepper the block is still at rest; with surface_traction: symmetric (no
//    pressure to balance it) the same stress pulls the surface inward;
//  - the same block (20 x 10 mm) under tau = T I resting on a wider wall floor: where its free
//    surface meets the floor, the floor's particles outside the pressure equation take the
//    n.tau.n of the polymer beside them, and the corner particle there is not pulled into the
//    floor (at 0, as before, it is: 24 times faster).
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
  const auto& surface = p.scalar_field(ViscoelasticStress::kPolymerSurfacePressure);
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
  const double pulled = speed_after_a_step("symmetric", nullptr);
  std::printf("max speed after a step: pressure %.3e, symmetric %.3e m/s; p inside %.2f Pa\n",
              balanced, pulled, interior);
  EXPECT_NEAR(interior, kT, 1e-3 * kT);
  EXPECT_GT(pulled, 1e-5);
  EXPECT_LT(balanced, 1e-3 * pulled);
}

// A polymer block under tau = T I resting on a wall floor that reaches 5 mm beyond either end:
// the downward speed, after one step, of the block's bottom-left corner particle (at x = 5.5,
// y = 0.5 mm), which has the floor's free-surface particles beside and below it.
double contact_line_speed_after_a_step(bool wall_pressure, double* wall_surface_pressure) {
  Scene s = load_scene_text(std::string(R"(
name: polymer_on_floor
dimension: 2
spacing: 0.001
time_step: {mode: fixed, dt: 1.0e-6}
pressure: {compressibility: 0.0}
materials:
  polymer: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-3}
  floor: {behaviour: fixed_wall}
bodies:
  - {name: block, material: polymer, shape: box, min: [0.005, 0.0], max: [0.025, 0.01]}
  - {name: floor, material: floor, shape: box, min: [0.0, -0.004], max: [0.03, 0.0],
     fill: block, layers: 2, dummy_layers: 2}
effects:
  - {type: viscoelasticity, model: ucm, relaxation_time: 0.1, polymer_viscosity: 10.0,
     surface_traction: pressure, wall_surface_pressure: )") +
                                (wall_pressure ? "true" : "false") + "}\n",
                            "polymer_on_floor", EffectRegistry::builtin());
  auto& p = s.world->particles;
  for (const char* f : {"tau_xx", "tau_yy"}) {
    auto& tau = p.scalar_field(f);
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == ParticleKind::Fluid) tau[i] = kT;
    }
  }
  s.stepper->step();
  const auto& surface = p.scalar_field(ViscoelasticStress::kPolymerSurfacePressure);
  double down = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    if (p.kind[i] == ParticleKind::Fluid && (x - Vec3(0.0055, 0.0005, 0.0)).norm() < 0.1 * kL0) {
      down = -p.velocity[i].y();
    }
    // The floor's top particle 1 mm beyond the block's left end: on the surface, next to the
    // fluid's corner.
    if (p.kind[i] == ParticleKind::Wall && std::abs(x.y() + 0.5 * kL0) < 0.1 * kL0 &&
        std::abs(x.x() - 0.0045) < 0.1 * kL0) {
      *wall_surface_pressure = surface[i];
    }
  }
  return down;
}

TEST(ViscoelasticSurfacePressure, WallBesideTheSurfaceTakesItsNormalStress) {
  double wall = -1.0, wall_at_zero = -1.0;
  const double contact = contact_line_speed_after_a_step(true, &wall);
  const double pulled = contact_line_speed_after_a_step(false, &wall_at_zero);
  std::printf(
      "corner particle's downward speed after a step: %.3e m/s (floor beside it at "
      "n.tau.n, %.2f Pa), %.3e m/s (at %.2f Pa)\n",
      contact, wall, pulled, wall_at_zero);
  EXPECT_NEAR(wall, kT, 0.05 * kT);
  EXPECT_EQ(wall_at_zero, 0.0);
  EXPECT_GT(pulled, 5e-5);  // pulled into the floor (8.9e-5 m/s in 1 us: 89 m/s^2)
  EXPECT_LT(std::abs(contact), 0.1 * pulled);
}

}  // namespace
}  // namespace mps
