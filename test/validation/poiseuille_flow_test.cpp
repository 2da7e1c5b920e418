// Start-up of plane Poiseuille flow against its analytic series solution: fluid between two walls
// 2h = 0.02 m apart, periodic along the flow (x), driven from rest by a body force g_x = 1 m/s^2,
// nu = 1e-3 m^2/s, so u_max = g h^2 / (2 nu) = 0.05 m/s and the viscous time h^2/nu = 0.1 s.
//   u(eta, t) = g/(2 nu) (h^2 - eta^2)
//             - sum_n 16 g h^2 / (nu pi^3) (-1)^n / (2n+1)^3 cos((2n+1) pi eta / 2h)
//                     exp(-(2n+1)^2 pi^2 nu t / (4 h^2)),   eta = y - h.
// 20 particles across the channel (l0 = 1 mm). The MPS Laplacian (Eq. 21) is exact for
// quadratics on a full lattice, so the error comes from the wall treatment. With the default
// mirrored no-slip (Viscosity, Morris et al. 1997) it measured 0.6 % of u_max at t = 0.05 s and
// 1.0 % at steady state (0.5 s); with wall particles simply at rest it is 10 % and 15 %
// (the no-slip plane then sits half a layer too far out). Tolerance 3 %: three times the
// measured error, well below the slip of the simpler wall treatment.
#include <gtest/gtest.h>

#include <cmath>

#include "mps_sim/scene/scene.hpp"
#include "mps_sim/sim/simulation_run.hpp"

namespace mps {
namespace {

const char* kChannel = R"(
name: poiseuille
dimension: 2
spacing: 0.001
domain: {min: [0.0, -0.01], max: [0.012, 0.03], periodic: [x]}
time_step: {mode: adaptive, max_dt: 0.0002, courant: 0.2}
materials:
  syrup: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-3}
  wall: {behaviour: fixed_wall}
bodies:
  - {name: fluid, material: syrup, shape: box, min: [0.0, 0.0], max: [0.012, 0.02]}
  - {name: walls, material: wall, shape: box, min: [0.0, 0.0], max: [0.012, 0.02], fill: hollow,
     open: [-x, +x]}
effects:
  - {type: gravity, g: [1.0, 0.0]}
  - {type: viscosity}
)";

constexpr double kG = 1.0, kNu = 1e-3, kH = 0.01;

double analytic(double y, double t) {
  const double eta = y - kH;
  double u = kG / (2 * kNu) * (kH * kH - eta * eta);
  for (int n = 0; n < 50; ++n) {
    const double k = (2 * n + 1) * M_PI / (2 * kH);
    u -= 16 * kG * kH * kH / (kNu * std::pow(M_PI, 3)) * ((n % 2) ? -1.0 : 1.0) /
         std::pow(2 * n + 1, 3) * std::cos(k * eta) * std::exp(-k * k * kNu * t);
  }
  return u;
}

// Largest |u_x - u_exact| over the fluid, relative to u_max.
double profile_error(const World& w) {
  const double umax = kG * kH * kH / (2 * kNu);
  double err = 0.0;
  const auto& p = w.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!moves_freely(p.kind[i])) continue;
    err = std::max(err, std::abs(p.velocity[i].x() - analytic(p.position[i].y(), w.time)));
  }
  return err / umax;
}

TEST(Poiseuille, StartUpAndSteadyProfileMatchTheSeriesSolution) {
  const auto registry = EffectRegistry::builtin();
  Scene scene = load_scene_text(kChannel, "poiseuille.yaml", registry);
  ASSERT_EQ(scene.world->count(ParticleKind::Fluid), 12u * 20u);
  for (const double t : {0.05, 0.5}) {
    RunOptions options;
    options.duration = t - scene.world->time;
    SimulationRun run(scene, options);
    const RunSummary s = run.run();
    ASSERT_TRUE(s.completed) << s.failure;
    const double err = profile_error(*scene.world);
    RecordProperty("error_at_" + std::to_string(t), std::to_string(err));
    EXPECT_LT(err, 0.03) << "at t = " << scene.world->time << " s";
    // The flow stays one-dimensional: no particle drifts across the channel.
    for (std::size_t i = 0; i < scene.world->particles.size(); ++i) {
      EXPECT_LT(std::abs(scene.world->particles.velocity[i].y()), 0.01 * 0.05);
    }
  }
}

}  // namespace
}  // namespace mps
