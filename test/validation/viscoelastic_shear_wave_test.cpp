// The viscoelastic effect in a particle flow: a decaying shear wave u_x = A(t) sin(k y) in a
// periodic box of an Oldroyd-B fluid (UCM polymer stress + Newtonian solvent). For this flow the
// upper-convected terms vanish from tau_xy's equation (tau_yy stays 0), so it is linear:
//     dA/dt = -(k / rho) B - nu_s k^2 A,     lambda dB/dt + B = mu0 k A,
// with tau_xy = B(t) cos(k y). The independent answer is this 2x2 ODE, integrated finely. With
// lambda = 0.5 s the wave oscillates (elastic shear wave, period 2.3 s) instead of decaying
// monotonically as a Newtonian fluid of the same viscosity would: the test also checks that A
// changes sign. Tolerance: 40 particles per wavelength; the MPS gradient and Laplacian of a sine
// on the lattice are within about 1 % of the exact ones, and A(t) stays within 1.0 % of A(0) of
// the exact curve over two seconds (measured, printed); it must stay within 3 %. The same holds
// in the log-conformation formulation (same ODE in other variables).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mps_sim/effects/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

constexpr double kL = 0.1, kSpacing = 0.0025, kRho = 1000.0, kLambda = 0.5, kMu0 = 1.0,
                 kNuS = 1.0e-4, kU = 0.01;

std::string scene_text(const std::string& formulation) {
  char buf[1024];
  std::snprintf(buf, sizeof buf, R"(
name: shear_wave
dimension: 2
spacing: %g
time_step: {mode: fixed, dt: 0.005}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-10}
materials:
  polymer: {behaviour: fluid, density: %g, viscosity: %g}
bodies:
  - {name: fluid, material: polymer, shape: box, min: [0.0, 0.0], max: [%g, %g]}
domain: {min: [0.0, 0.0], max: [%g, %g], periodic: [x, y]}
effects:
  - {type: viscosity, no_slip: wall_velocity}
  - {type: viscoelasticity, model: ucm, relaxation_time: %g, polymer_viscosity: %g,
     formulation: %s}
)",
                kSpacing, kRho, kNuS, kL, kL, kL, kL, kLambda, kMu0, formulation.c_str());
  return buf;
}

// A(t) of the exact ODE by RK4 with a small step.
double exact_amplitude(double t_end) {
  const double k = 2.0 * M_PI / kL;
  double a = kU, b = 0.0;
  const int n = 20000;
  const double h = t_end / n;
  auto f = [&](double a_, double b_, double& da, double& db) {
    da = -(k / kRho) * b_ - kNuS * k * k * a_;
    db = (kMu0 * k * a_ - b_) / kLambda;
  };
  for (int s = 0; s < n; ++s) {
    double a1, b1, a2, b2, a3, b3, a4, b4;
    f(a, b, a1, b1);
    f(a + 0.5 * h * a1, b + 0.5 * h * b1, a2, b2);
    f(a + 0.5 * h * a2, b + 0.5 * h * b2, a3, b3);
    f(a + h * a3, b + h * b3, a4, b4);
    a += h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
    b += h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4);
  }
  return a;
}

// Both formulations of the polymer stress: tau itself, and log-conformation (psi = log c).
class ViscoelasticShearWave : public ::testing::TestWithParam<std::string> {};

TEST_P(ViscoelasticShearWave, OscillatesAsTheOldroydBSolution) {
  mps::Scene scene = mps::load_scene_text(scene_text(GetParam()), "shear_wave",
                                          mps::EffectRegistry::builtin(), {});
  mps::World& w = *scene.world;
  const double k = 2.0 * M_PI / kL;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    w.particles.velocity[i] = mps::Vec3(kU * std::sin(k * w.particles.position[i].y()), 0, 0);
  }
  auto amplitude = [&] {
    double s = 0.0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      s += w.particles.velocity[i].x() * std::sin(k * w.particles.position[i].y());
    }
    return 2.0 * s / static_cast<double>(w.particles.size());
  };
  double worst = 0.0, smallest = kU;
  for (double t_check = 0.25; t_check <= 2.0 + 1e-9; t_check += 0.25) {
    while (w.time < t_check - 1e-9) scene.stepper->step();
    const double a = amplitude(), exact = exact_amplitude(w.time);
    std::printf("t=%.2f  A/A0 = %+.4f  exact %+.4f\n", w.time, a / kU, exact / kU);
    worst = std::max(worst, std::abs(a - exact) / kU);
    smallest = std::min(smallest, a);
    EXPECT_NEAR(a, exact, 0.03 * kU) << "t=" << w.time;
  }
  std::printf("largest |A - A_exact| / A0 = %.4f\n", worst);
  EXPECT_LT(smallest, -0.05 * kU) << "the elastic wave must swing back (A < 0)";
}

INSTANTIATE_TEST_SUITE_P(Formulation, ViscoelasticShearWave,
                         ::testing::Values("stress", "log_conformation"));

}  // namespace
