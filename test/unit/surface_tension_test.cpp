// The surface-tension effect's pieces (effects/surface_tension.hpp) on lattice bodies, before
// any motion: the curvature is 0 on a flat surface and 1/r on a circle; the pressure it
// prescribes on the surface is Laplace's, 0 on a flat surface, gamma / R on a disc and 2 gamma / R
// on a sphere of radius R; its time-step limit is Brackbill's.
// The bodies are lattices, so their surfaces are staircases: the outermost particles of a disc of
// R = 10 l0 stand at radii 9-10 l0, and the surface, l0/2 outside them, wanders by about l0/2 =
// 5 % of R around R. Budget for a mean over the surface: that wander, and the curvature's own
// discretisation on a smoothed colour function (radius re_st = 3.1 l0): 15 %. Measured: +5.4 %
// (disc, 15.2 Pa against 14.4) and +5.8 % (sphere, 30.5 Pa against 28.8).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

std::string scene_with(const std::string& body, int dimension = 2) {
  return R"(
name: st
dimension: )" +
         std::to_string(dimension) + R"(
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
Scene first_step(const std::string& body, int dimension = 2) {
  Scene s = load_scene_text(scene_with(body, dimension), "st", EffectRegistry::builtin());
  s.stepper->step();
  return s;
}

TEST(SurfaceTension, FlatSurfaceHasNoCurvature) {
  Scene s =
      first_step("{name: slab, material: water, shape: box, min: [0.0, 0.0], max: [0.02, 0.01]}");
  const auto& p = s.world->particles;
  const auto& kappa = p.scalar_field("curvature");
  const auto& laplace = p.scalar_field("surface_pressure");
  int checked = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    // The top face, away from the corners (3 re_st).
    if (x.y() > 0.0095 && x.x() > 0.005 && x.x() < 0.015) {
      EXPECT_NEAR(kappa[i], 0.0, 1.0) << "x = " << x.x();      // 1/m, against 1/R = 200 of a drop
      EXPECT_NEAR(laplace[i], 0.0, 0.072) << "x = " << x.x();  // Pa, against gamma/R = 14.4
      ++checked;
    }
  }
  EXPECT_GT(checked, 15);
}

TEST(SurfaceTension, CircleHasCurvatureOneOverRAndLaplacePressure) {
  const double R = 0.005, gamma = 0.072;
  Scene s =
      first_step("{name: drop, material: water, shape: disc, center: [0.0, 0.0], radius: 0.005}");
  const auto& p = s.world->particles;
  const auto& kappa = p.scalar_field("curvature");
  const auto& laplace = p.scalar_field("surface_pressure");
  // The outermost particles of the lattice disc stand at radii 4.5-5.0 mm (a staircase); their
  // mean curvature must be that of their mean radius.
  double sum_kappa = 0.0, sum_r = 0.0, sum_p = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.on_surface[i]) continue;
    sum_kappa += kappa[i];
    sum_r += p.position[i].norm();
    sum_p += laplace[i];
    ++n;
  }
  ASSERT_GT(n, 20);
  const double expected = n / sum_r;
  std::printf(
      "disc: mean curvature %.4g 1/m (1 / mean radius %.4g), mean surface pressure %.4g "
      "Pa (gamma / R %.4g)\n",
      sum_kappa / n, expected, sum_p / n, gamma / R);
  EXPECT_NEAR(sum_kappa / n, expected, 0.15 * expected);
  EXPECT_NEAR(sum_p / n, gamma / R, 0.15 * gamma / R) << "Laplace, 2D";
}

TEST(SurfaceTension, SphereHasLaplacePressureTwoGammaOverR) {
  const double R = 0.005, gamma = 0.072;
  Scene s = first_step(
      "{name: drop, material: water, shape: sphere, center: [0.0, 0.0, 0.0], radius: 0.005}", 3);
  const auto& p = s.world->particles;
  const auto& laplace = p.scalar_field("surface_pressure");
  double sum_p = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.on_surface[i]) continue;
    sum_p += laplace[i];
    ++n;
  }
  ASSERT_GT(n, 200);
  std::printf("sphere: mean surface pressure %.4g Pa over %d particles (2 gamma / R %.4g)\n",
              sum_p / n, n, 2 * gamma / R);
  EXPECT_NEAR(sum_p / n, 2 * gamma / R, 0.15 * 2 * gamma / R) << "Laplace, 3D";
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
