// The surface-tension effect alone (section 4, Eq. 29) against Laplace's law: a drop at rest
// has the pressure gamma kappa inside, kappa = 1/R in 2D and 2/R in 3D, above the outside's 0;
// an air bubble at the centre of the drop adds gamma / R_bubble across its own interface
// (config/scenes/laplace_drop_2d.yaml). R is the radius of the particles' area (volume),
// sqrt(N l0^2 / pi), which is where the surface they stand for lies. The pressure is averaged
// over the particles within R/2 of the centre (resp. of the bubble's) and over the second half
// of 0.2 s, after the lattice drop has relaxed.
// Tolerance: the curvature is measured at the surface particles, which stand l0/2 inside the
// surface; their positions on a relaxed drop are known to about a quarter of that, and kappa to
// about l0 / (2R) in relative terms, plus 1 % of pressure noise: 6 % at R = 10 l0 and 3.5 % at
// R = 20 l0 (measured: 4.0 % and 1.9 %; 3D at 10 l0 3.2 %; bubble: water 2.8 %, jump 2.3 %). It
// must also fall when the drop is resolved twice as finely.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

constexpr double kGamma = 0.072;  // the scene's coefficient
constexpr double kSpacing = 0.0005;

struct Measured {
  double pressure = 0.0;        // mean over the inner particles of material `inner`
  double outer_pressure = 0.0;  // mean over the middle of the annulus (bubble case)
  double inner_radius = 0.0;    // of material `inner`'s area (volume)
  double outer_radius = 0.0;    // of all particles
};

mps::Vec3 centroid(const mps::World& w) {
  mps::Vec3 c = mps::Vec3::Zero();
  for (const auto& x : w.particles.position) c += x;
  return c / static_cast<double>(w.particles.size());
}

double radius_of(std::size_t count, int d) {
  const double v = static_cast<double>(count) * std::pow(kSpacing, d);
  return d == 3 ? std::cbrt(3.0 * v / (4.0 * M_PI)) : std::sqrt(v / M_PI);
}

// Runs the drop scene with the overrides; `inner` is the material whose pressure is measured.
Measured run(const std::vector<std::string>& overrides, mps::Index inner) {
  mps::Scene scene =
      mps::load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/laplace_drop_2d.yaml",
                      mps::EffectRegistry::builtin(), overrides);
  mps::World& w = *scene.world;
  const auto& p = w.particles;
  const int d = w.dimension();
  std::size_t inner_count = 0;
  for (const auto m : p.material) inner_count += m == inner;
  Measured out;
  out.inner_radius = radius_of(inner_count, d);
  out.outer_radius = radius_of(p.size(), d);
  const double duration = 0.2;
  int samples = 0;
  while (w.time < duration - 1e-9) {
    scene.stepper->step();
    if (w.time < 0.5 * duration || w.step % 5 != 0) continue;
    const mps::Vec3 c = centroid(w);
    double in = 0.0, mid = 0.0;
    int n_in = 0, n_mid = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double r = (p.position[i] - c).norm();
      if (p.material[i] == inner && r < 0.5 * out.inner_radius) {
        in += p.pressure[i];
        ++n_in;
      }
      const double middle = 0.5 * (out.inner_radius + out.outer_radius);
      if (p.material[i] != inner && std::abs(r - middle) < 0.1 * out.outer_radius) {
        mid += p.pressure[i];
        ++n_mid;
      }
    }
    out.pressure += in / n_in;
    out.outer_pressure += n_mid > 0 ? mid / n_mid : 0.0;
    ++samples;
  }
  out.pressure /= samples;
  out.outer_pressure /= samples;
  return out;
}

double tolerance(double radius) {
  return kSpacing / (2.0 * radius) + 0.01;
}

TEST(LaplacePressure, DropIn2DConvergesToGammaOverR) {
  std::vector<double> errors;
  for (const double radius : {0.005, 0.01}) {  // 10 l0 and 20 l0
    const Measured m = run({"bodies[1].radius=" + std::to_string(radius)}, 1);
    const double exact = kGamma / m.inner_radius;
    const double error = std::abs(m.pressure - exact) / exact;
    std::printf("2D drop R = %.1f l0: p = %.3f Pa, gamma/R = %.3f Pa, error %.2f %%\n",
                m.inner_radius / kSpacing, m.pressure, exact, 100.0 * error);
    EXPECT_LT(error, tolerance(m.inner_radius));
    errors.push_back(error);
  }
  EXPECT_LT(errors[1], errors[0]) << "the error must fall with resolution";
}

TEST(LaplacePressure, DropIn3DIsTwoGammaOverR) {
  const Measured m = run({"dimension=3", "bodies[1].center=[0.0, 0.0, 0.0]",
                          "bodies[0].center=[0.0, 0.0, 0.0]", "probes[0].point=[0.0, 0.0, 0.0]"},
                         1);
  const double exact = 2.0 * kGamma / m.inner_radius;
  const double error = std::abs(m.pressure - exact) / exact;
  std::printf("3D drop R = %.1f l0: p = %.3f Pa, 2 gamma/R = %.3f Pa, error %.2f %%\n",
              m.inner_radius / kSpacing, m.pressure, exact, 100.0 * error);
  EXPECT_LT(error, tolerance(m.inner_radius));
}

// Two interfaces: the drop's free surface (held at the Laplace pressure) and the bubble's
// interface with the water (the force gamma kappa delta n across it). Both phases have the
// same density here; other density ratios are the bubble scene's (stability_bubble).
TEST(LaplacePressure, BubbleInADropAddsGammaOverItsRadius) {
  const Measured m = run({"bodies[0].active=true", "bodies[1].radius=0.012"}, 0);
  const double water = kGamma / m.outer_radius;
  const double jump = kGamma / m.inner_radius;
  std::printf(
      "bubble R = %.1f l0 in a drop of %.1f l0: p_water = %.3f Pa (gamma/R_drop %.3f), "
      "p_air - p_water = %.3f Pa (gamma/R_bubble %.3f)\n",
      m.inner_radius / kSpacing, m.outer_radius / kSpacing, m.outer_pressure, water,
      m.pressure - m.outer_pressure, jump);
  EXPECT_NEAR(m.outer_pressure, water, tolerance(m.outer_radius) * water);
  EXPECT_NEAR(m.pressure - m.outer_pressure, jump, tolerance(m.inner_radius) * jump);
}

}  // namespace
