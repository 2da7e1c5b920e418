// The viscoelastic effect in a particle flow: a decaying shear wave u_x = A(t) sin(k y) in a
// periodic box of an Oldroyd-B fluid (UCM polymer stress + Newtonian solvent;
// config/scenes/viscoelastic_shear_wave_2d.yaml). The independent answer is the wave's exact
// 2x2 ODE (app/shear_wave.hpp), integrated finely. With lambda = 0.5 s the wave
// oscillates (elastic shear wave, period 2.3 s) instead of decaying monotonically as a
// Newtonian fluid of the same viscosity would: the test also checks that A changes sign.
// Tolerance: 40 particles per wavelength; the MPS gradient and Laplacian of a sine on the
// lattice are within about 1 % of the exact ones, and A(t) stays within 0.63 % of A(0) of the
// exact curve over two seconds (measured, printed; 1.0 % with the plain operators,
// velocity_gradient and stress_divergence: mps); it must stay within 3 %. The same holds in
// the log-conformation formulation (the same ODE in other variables).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "mps_sim/app/shear_wave.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

// Both formulations of the polymer stress: tau itself, and log-conformation (psi = log c).
class ViscoelasticShearWave : public ::testing::TestWithParam<std::string> {};

TEST_P(ViscoelasticShearWave, OscillatesAsTheOldroydBSolution) {
  mps::Scene scene = mps::load_scene(
      std::string(MPS_SOURCE_DIR) + "/config/scenes/viscoelastic_shear_wave_2d.yaml",
      mps::EffectRegistry::builtin(), {"effects[1].formulation=" + GetParam()});
  mps::World& w = *scene.world;
  const mps::OldroydBShearWave wave;
  ASSERT_EQ(w.materials[0].density, wave.density);  // the scene is the one the ODE describes
  ASSERT_EQ(w.materials[0].viscosity, wave.solvent_nu);
  wave.start(w);
  double worst = 0.0, smallest = wave.amplitude0;
  for (double t_check = 0.25; t_check <= 2.0 + 1e-9; t_check += 0.25) {
    while (w.time < t_check - 1e-9) scene.stepper->step();
    const double a = wave.amplitude(w), exact = wave.exact_amplitude(w.time);
    std::printf("t=%.2f  A/A0 = %+.4f  exact %+.4f\n", w.time, a / wave.amplitude0,
                exact / wave.amplitude0);
    worst = std::max(worst, std::abs(a - exact) / wave.amplitude0);
    smallest = std::min(smallest, a);
    EXPECT_NEAR(a, exact, 0.03 * wave.amplitude0) << "t=" << w.time;
  }
  std::printf("largest |A - A_exact| / A0 = %.4f\n", worst);
  EXPECT_LT(smallest, -0.05 * wave.amplitude0) << "the elastic wave must swing back (A < 0)";
}

INSTANTIATE_TEST_SUITE_P(Formulation, ViscoelasticShearWave,
                         ::testing::Values("stress", "log_conformation"));

}  // namespace
