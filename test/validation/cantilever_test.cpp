// The elastic solid alone (Elasticity, Eq. 40-42): a 2D cantilever (plane strain) clamped at
// x = 0, loaded by its own weight switched on at t = 0. Euler-Bernoulli theory gives
//  - the static tip deflection  delta = q L^4 / (8 E' I), q = rho g h, I = h^3 / 12,
//  - the first bending period   T = 2 pi / (1.8751^2) L^2 sqrt(rho h / (E' I)),
// with E' = E / (1 - nu^2) in plane strain. Undamped, the tip oscillates about delta (between 0
// and 2 delta) with period T: its mean over whole periods is delta.
//
// Tolerances. At L/h = 10 shear (Timoshenko) adds about 1 % to the deflection and lowers the
// frequency by about as much. Eight particles through the thickness carry a lumped second moment
// sum y^2 l0 = 42 l0^3 against h^3/12 = 42.7 l0^3 (1.6 % softer). The particle clamp is a little
// compliant: at 5, 8 and 10 particles through the thickness the deflection comes out +2.4, +6.3
// and +4.9 % and the period +5.1, +2.9 and +2.4 % above theory (measured), so the discretisation
// error has settled and what remains is the clamp and shear. Deflection within 8 %, period within
// 5 %. With the linear gradient (gradient: linear) the same beam is 21 % too soft: the test would
// catch a regression to it.
//
// The implicit integrator (integrator: implicit) reaches the static deflection by backward-Euler
// steps of 5 ms (a quarter period: the oscillation is damped out within the run) on the same
// bonds and stress, its hourglass term in the exact-gradient form (Elasticity::energy): within the
// same 8 % of theory (measured +3.7 %; the explicit run's mean +6.5 %).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

constexpr double kL = 0.1, kH = 0.01, kSpacing = 0.00125;  // 80 x 8 particles
constexpr double kE = 1.0e8, kNu = 0.3, kRho = 1000.0, kG = 9.81;

std::string scene_text(const std::string& strain, const std::string& integrator = "explicit",
                       double dt = 2.0e-4) {
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"(
name: cantilever
dimension: 2
spacing: %g
time_step: {mode: fixed, dt: %g}
materials:
  steel_like: {behaviour: elastic_solid, density: %g, youngs_modulus: %g, poisson_ratio: %g}
  clamp: {behaviour: fixed_wall}
bodies:
  - {name: beam, material: steel_like, shape: box, min: [0.0, 0.0], max: [%g, %g]}
  - {name: clamp, material: clamp, shape: box, min: [-0.01, 0.0], max: [0.0, %g], fill: block}
effects:
  - {type: gravity, g: [0.0, %g]}
  - {type: elasticity, anchors: [clamp], volumetric_strain: %s, integrator: %s}
domain: {min: [-0.05, -0.1], max: [0.25, 0.1]}
)",
                kSpacing, dt, kRho, kE, kNu, kL, kH, kH, -kG, strain.c_str(), integrator.c_str());
  return buf;
}

struct Trace {
  std::vector<double> t, y;
};

Trace run(const std::string& strain, double duration, const std::string& integrator = "explicit",
          double dt = 2.0e-4) {
  mps::Scene scene = mps::load_scene_text(scene_text(strain, integrator, dt), "cantilever",
                                          mps::EffectRegistry::builtin(), {});
  auto& w = *scene.world;
  Trace tr;
  while (w.time < duration) {
    scene.stepper->step();
    double sum = 0.0;
    int count = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      if (w.particles.kind[i] == mps::ParticleKind::Solid &&
          w.particles.position[i].x() > kL - 2.0 * kSpacing) {
        sum += w.particles.position[i].y();
        ++count;
      }
    }
    tr.t.push_back(w.time);
    tr.y.push_back(sum / count - 0.5 * kH);
  }
  return tr;
}

// Mean of y over [t0, t1] and the period from the times y crosses that mean downwards.
void analyse(const Trace& tr, double& mean, double& period) {
  mean = 0.0;
  for (double y : tr.y) mean += y;
  mean /= static_cast<double>(tr.y.size());
  std::vector<double> crossings;
  for (std::size_t k = 1; k < tr.y.size(); ++k) {
    if (tr.y[k - 1] > mean && tr.y[k] <= mean) {
      const double s = (tr.y[k - 1] - mean) / (tr.y[k - 1] - tr.y[k]);
      crossings.push_back(tr.t[k - 1] + s * (tr.t[k] - tr.t[k - 1]));
    }
  }
  period = crossings.size() >= 2
               ? (crossings.back() - crossings.front()) / static_cast<double>(crossings.size() - 1)
               : 0.0;
}

double beam_theory_deflection() {
  const double e_plane = kE / (1.0 - kNu * kNu);
  const double inertia = kH * kH * kH / 12.0;
  return kRho * kG * kH * std::pow(kL, 4) / (8.0 * e_plane * inertia);
}

TEST(Cantilever, StaticDeflectionAndPeriodMatchBeamTheory) {
  const double e_plane = kE / (1.0 - kNu * kNu);
  const double inertia = kH * kH * kH / 12.0;
  const double deflection = beam_theory_deflection();
  const double period =
      2.0 * M_PI / (1.8751 * 1.8751) * kL * kL * std::sqrt(kRho * kH / (e_plane * inertia));
  // Two whole periods (the mean is taken over whole periods of the simulated motion).
  const Trace tr = run("deformation_gradient", 2.0 * period);
  double mean = 0.0, measured_period = 0.0;
  analyse(tr, mean, measured_period);
  std::printf("cantilever: tip deflection %.4g m (theory %.4g), period %.4g s (theory %.4g)\n",
              -mean, deflection, measured_period, period);
  EXPECT_NEAR(-mean, deflection, 0.08 * deflection);
  EXPECT_NEAR(measured_period, period, 0.05 * period);
}

TEST(Cantilever, ImplicitStepsReachTheStaticDeflection) {
  const double deflection = beam_theory_deflection();
  const Trace tr = run("deformation_gradient", 0.12, "implicit", 5.0e-3);
  const double tip = -tr.y.back();
  // Settled: the last two steps differ by far less than the tolerance.
  const double change = std::abs(tr.y.back() - tr.y[tr.y.size() - 2]);
  std::printf("implicit cantilever: tip deflection %.4g m (theory %.4g), last step moved %.2g m\n",
              tip, deflection, change);
  EXPECT_LT(change, 1e-3 * deflection);
  EXPECT_NEAR(tip, deflection, 0.08 * deflection);
}

}  // namespace
