// The velocity gradient the viscoelastic effect advances the polymer stress with (L = grad u,
// Eq. 38; velocity_gradient: mps | renormalised, in effects/viscoelastic/viscoelastic_stress.hpp)
// on a 2D lattice block of UCM polymer (30 x 10 mm, l0 = 1 mm) in planar extension
// u = (rate x, -rate y) about its centre, from tau = 0, over one step of dt = 1e-6 s: every
// particle sees the same L, so every particle's tau_xx after the step is the value its ODE gives
// (2 G rate dt to first order, G = mu0 / lambda). The plain MPS gradient is exact inside (a full
// lattice) but sees at a free surface only the neighbours that are there: short there by about
// the missing share. The renormalised gradient is exact for a linear field everywhere, corners
// included.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tensioned_polymer_block.hpp"

namespace mps {
namespace {

using test::kHeight;
using test::kL0;
using test::kWidth;

constexpr double kRate = 10.0;     // 1/s
constexpr double kDt = 1.0e-6;     // s
constexpr double kG = 10.0 / 0.1;  // mu0 / lambda of the block's UCM polymer, Pa

// tau_xx of every particle after one step of the planar extension.
std::vector<double> tau_xx_after_extension(const std::string& gradient) {
  Scene s = test::tensioned_polymer_block("velocity_gradient: " + gradient);
  World& w = *s.world;
  auto& p = w.particles;
  const Vec3 centre(0.5 * kWidth, 0.5 * kHeight, 0.0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3 x = p.position[i] - centre;
    p.velocity[i] = Vec3(kRate * x.x(), -kRate * x.y(), 0.0);
  }
  NeighborSearch neighbors;
  neighbors.build(p.position, w.domain, (w.radii.largest() + 0.3) * kL0);
  const MpsOperators ops(w, neighbors);
  std::vector<Vec3> acc(p.size(), Vec3::Zero());
  for (const auto& e : s.stepper->pipeline()) {
    if (dynamic_cast<const ViscoelasticStress*>(e.get())) {
      e->add_acceleration(EffectContext{w, ops, kDt}, acc);
    }
  }
  return p.scalar_field("tau_xx");
}

// The particle nearest the block's bottom-left corner, at (0.5, 0.5) mm.
std::size_t corner_particle(const Scene& s) {
  const auto& x = s.world->particles.position;
  std::size_t best = 0;
  for (std::size_t i = 1; i < x.size(); ++i) {
    if (x[i].norm() < x[best].norm()) best = i;
  }
  return best;
}

TEST(ViscoelasticVelocityGradient, RenormalisedIsExactAtTheFreeSurface) {
  const std::vector<double> renormalised = tau_xx_after_extension("renormalised");
  const std::vector<double> plain = tau_xx_after_extension("mps");
  const double expected = 2.0 * kG * kRate * kDt;  // first order; the step's own error ~ rate dt
  const Scene s = test::tensioned_polymer_block("");
  const std::size_t corner = corner_particle(s);
  double worst_renormalised = 0.0, worst_plain = 0.0;
  for (std::size_t i = 0; i < renormalised.size(); ++i) {
    worst_renormalised = std::max(worst_renormalised, std::abs(renormalised[i] / expected - 1.0));
    worst_plain = std::max(worst_plain, std::abs(plain[i] / expected - 1.0));
  }
  std::printf(
      "tau_xx / (2 G rate dt) at the corner: renormalised %.6f, plain %.6f; worst over "
      "the block: %.2e, %.2e off\n",
      renormalised[corner] / expected, plain[corner] / expected, worst_renormalised, worst_plain);
  EXPECT_LT(worst_renormalised, 1e-4);  // the step's own error, rate dt = 1e-5
  EXPECT_LT(plain[corner], 0.8 * expected);
  EXPECT_GT(worst_plain, 0.2);
}

}  // namespace
}  // namespace mps
