// The viscoelastic effect's free-surface option (viscoelasticity surface_traction, in
// effects/viscoelastic/viscoelastic_stress.hpp) on a 2D lattice block at rest holding a uniform
// polymer tension tau_xx = T:
//  - by default (the gradient of differences) uniform stress exerts no force anywhere;
//  - with surface_traction the interior still feels none, and each end of the block is pulled
//    inward by the traction of the continuum, -tau.n: the force per depth summed over the right
//    half of the block is -T H (H the block's height) and over the left half +T H, and there is no
//    force across the stress (tau_xx only: no y force).
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "tensioned_polymer_block.hpp"

namespace mps {
namespace {

using test::kHeight;
using test::kL0;
using test::kRho;
using test::kT;
using test::kWidth;

Scene block(bool traction) {
  return test::tensioned_polymer_block(std::string("surface_traction: ") +
                                       (traction ? "symmetric" : "none"));
}

TEST(ViscoelasticSurfaceTraction, UniformStressExertsNoForceWithTheDifferenceGradient) {
  Scene s = block(false);
  const auto acc = test::tension_acceleration(s);
  for (std::size_t i = 0; i < acc.size(); ++i) {
    EXPECT_LT(acc[i].norm(), 1e-9) << "particle " << i;
    if (HasFailure()) break;
  }
}

TEST(ViscoelasticSurfaceTraction, EndsArePulledInwardByTheTension) {
  Scene s = block(true);
  const auto acc = test::tension_acceleration(s);
  const auto& x = s.world->particles.position;
  const double re = s.world->re_gradient();
  double right = 0.0, left = 0.0;  // force per depth, N/m: sum rho a l0^2
  int interior = 0;
  for (std::size_t i = 0; i < acc.size(); ++i) {
    const double f = kRho * acc[i].x() * kL0 * kL0;
    (x[i].x() > 0.5 * kWidth ? right : left) += f;
    EXPECT_EQ(acc[i].y(), 0.0) << "particle " << i;
    const double to_surface = std::min({x[i].x(), kWidth - x[i].x(), x[i].y(), kHeight - x[i].y()});
    if (to_surface > re + kL0) {
      EXPECT_LT(acc[i].norm(), 1e-6 * kT / (kRho * kL0)) << "interior particle " << i;
      ++interior;
    }
    if (HasFailure()) break;
  }
  std::printf("force per depth: right %.4f, left %.4f N/m (T H = %.4f), %d interior\n", right, left,
              kT * kHeight, interior);
  EXPECT_GT(interior, 50);
  EXPECT_NEAR(right, -kT * kHeight, 0.2 * kT * kHeight);
  EXPECT_NEAR(left, kT * kHeight, 0.2 * kT * kHeight);
  EXPECT_NEAR(left + right, 0.0, 1e-9 * kT * kHeight);
}

}  // namespace
}  // namespace mps
