// The surface-tension effect's pieces (effects/surface_tension.hpp) on lattice bodies, before
// any motion: the curvature is 0 on a flat surface and 1/r on a circle, the Laplace pressure
// it prescribes on the surface follows, and its time-step limit is Brackbill's.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

std::string scene_with(const std::string& body) {
  return R"(
name: st
dimension: 2
spacing: 0.0005
time_step: {mode: fixed, dt: 1.0e-6}
pressure: {surface_detector: occupancy, minimum_pressure_gradient: false}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-4}
bodies:
  - )" + body +
         R"(
effects:
  - {type: surface_tension, coefficient: 0.072}
)";
}

// One step of 1 us: the fields are those of the lattice as built.
Scene first_step(const std::string& body) {
  Scene s = load_scene_text(scene_with(body), "st", EffectRegistry::builtin());
  s.stepper->step();
  return s;
}

TEST(SurfaceTension, FlatSurfaceHasNoCurvature) {
  Scene s =
      first_step("{name: slab, material: water, shape: box, min: [0.0, 0.0], max: [0.02, 0.01]}");
  const auto& p = s.world->particles;
  const auto& kappa = p.scalar_field("curvature");
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    // The top face, away from the corners (3 re_st).
    if (x.y() > 0.0095 && x.x() > 0.005 && x.x() < 0.015) {
      EXPECT_NEAR(kappa[i], 0.0, 1.0) << "x = " << x.x();  // 1/m, against 1/R = 200 of a drop
      ++checked;
    }
  }
  EXPECT_GT(checked, 15);
}

TEST(SurfaceTension, CircleHasCurvatureOneOverR) {
  Scene s =
      first_step("{name: drop, material: water, shape: disc, center: [0.0, 0.0], radius: 0.005}");
  const auto& p = s.world->particles;
  const auto& kappa = p.scalar_field("curvature");
  const auto& laplace = p.scalar_field("surface_pressure");
  // The outermost particles of the lattice disc stand at radii 4.5-5.0 mm (a staircase); their
  // mean curvature must be that of their mean radius.
  double sum_kappa = 0.0, sum_r = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.on_surface[i]) continue;
    sum_kappa += kappa[i];
    sum_r += p.position[i].norm();
    ++n;
    // Laplace at the surface l0/2 outside the particle: gamma kappa / (1 + kappa l0 / 2).
    EXPECT_NEAR(laplace[i], 0.072 * kappa[i] / (1.0 + kappa[i] * 0.00025), 1e-9);
  }
  ASSERT_GT(n, 20);
  const double expected = n / sum_r;
  EXPECT_NEAR(sum_kappa / n, expected, 0.15 * expected);
}

TEST(SurfaceTension, TimeStepIsTheCapillaryLimit) {
  Scene s = load_scene_text(
      scene_with("{name: drop, material: water, shape: disc, center: [0.0, 0.0], radius: 0.005}"),
      "st", EffectRegistry::builtin());
  const TimeStepLimit limit = s.stepper->pipeline().back()->time_step_limit(*s.world);
  EXPECT_EQ(limit.reason, "capillary");
  EXPECT_NEAR(limit.dt, std::sqrt(1000.0 * std::pow(0.0005, 3) / (2.0 * M_PI * 0.072)), 1e-12);
}

}  // namespace
}  // namespace mps
