// n0 (Eq. 18) and lambda (Eq. 22) of the reference lattice, against
//  - a brute-force sum written here over a much larger lattice than the engine's,
//  - closed forms written out by hand for re = 2.1 l0 (the neighbours at distances 1, sqrt 2 and 2,
//    four of each in 2D; six, twelve, eight and six at 1, sqrt 2, sqrt 3, 2 in 3D),
// and lambda / l0^2 and n0 must not depend on l0 (both are sums over the same dimensionless
// lattice; only lambda carries the units m^2).
// Tolerance 1e-12 relative: the sums have a few dozen to a few hundred O(1) terms, so rounding is
// ~1e-15; 1e-12 leaves room for a different summation order, but a missing neighbour (one term,
// >= 0.05 of ~6) or a wrong radius would be ~1e-2.
#include "mps_sim/mps/reference_density.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mps {
namespace {

constexpr double kRelTol = 1e-12;

struct LatticeSums {
  double n0 = 0.0;
  double lambda = 0.0;
};

// Eq. 17 and 22 summed over every lattice point within +-12 spacings (far beyond any radius used).
LatticeSums brute_force(int dimension, double l0, double re_over_l0) {
  const double re = re_over_l0 * l0;
  const int reach = 12;
  const int kz = dimension == 3 ? reach : 0;
  double n0 = 0.0, r2w = 0.0;
  for (int i = -reach; i <= reach; ++i) {
    for (int j = -reach; j <= reach; ++j) {
      for (int k = -kz; k <= kz; ++k) {
        const double r = l0 * std::sqrt(double(i * i + j * j + k * k));
        if (r <= 0.0 || r >= re) continue;
        const double w = re / r - 1.0;
        n0 += w;
        r2w += r * r * w;
      }
    }
  }
  return {n0, r2w / n0};
}

KernelRadii radii(double number_density, double gradient, double laplacian) {
  KernelRadii r;
  r.number_density = number_density;
  r.gradient = gradient;
  r.laplacian = laplacian;
  return r;
}

void expect_rel_near(double actual, double expected) {
  EXPECT_NEAR(actual, expected, kRelTol * std::abs(expected));
}

TEST(ReferenceDensity, KnownValue2D) {
  // 4 (2.1 - 1) + 4 (2.1 / sqrt 2 - 1) + 4 (2.1 / 2 - 1) = 6.53970 (the chapter's 6.539).
  const double w1 = 1.1, w2 = 2.1 / std::sqrt(2.0) - 1.0, w4 = 0.05;
  const double n0 = 4.0 * (w1 + w2 + w4);
  const double lambda = 4.0 * (1.0 * w1 + 2.0 * w2 + 4.0 * w4) / n0;  // in units of l0^2
  EXPECT_NEAR(n0, 6.539697, 1e-6);

  const ReferenceDensity ref = reference_density(2, 1.0, radii(2.1, 2.1, 2.1));
  expect_rel_near(ref.n0_number_density, n0);
  expect_rel_near(ref.n0_gradient, n0);
  expect_rel_near(ref.n0_laplacian, n0);
  expect_rel_near(ref.lambda, lambda);
}

TEST(ReferenceDensity, KnownValue3D) {
  const double w1 = 1.1, w2 = 2.1 / std::sqrt(2.0) - 1.0, w3 = 2.1 / std::sqrt(3.0) - 1.0,
               w4 = 0.05;
  const double n0 = 6.0 * w1 + 12.0 * w2 + 8.0 * w3 + 6.0 * w4;  // 14.4186
  const double lambda = (6.0 * w1 + 24.0 * w2 + 24.0 * w3 + 24.0 * w4) / n0;
  EXPECT_NEAR(n0, 14.418575, 1e-6);

  const ReferenceDensity ref = reference_density(3, 1.0, radii(2.1, 2.1, 2.1));
  expect_rel_near(ref.n0_number_density, n0);
  expect_rel_near(ref.lambda, lambda);
}

TEST(ReferenceDensity, MatchesBruteForceForEachRadius) {
  // Distinct radii per operator, so a mix-up between them shows.
  const KernelRadii r = radii(2.1, 2.6, 3.1);
  for (int d : {2, 3}) {
    for (double l0 : {1.0, 0.025, 3.7e-4}) {
      SCOPED_TRACE("d=" + std::to_string(d) + " l0=" + std::to_string(l0));
      const ReferenceDensity ref = reference_density(d, l0, r);
      expect_rel_near(ref.n0_number_density, brute_force(d, l0, 2.1).n0);
      expect_rel_near(ref.n0_gradient, brute_force(d, l0, 2.6).n0);
      const LatticeSums lap = brute_force(d, l0, 3.1);
      expect_rel_near(ref.n0_laplacian, lap.n0);
      expect_rel_near(ref.lambda, lap.lambda);  // lambda uses the Laplacian radius
    }
  }
}

TEST(ReferenceDensity, LargeRadius) {
  // A radius beyond the usual 3.1 l0 still sums the whole ball.
  const ReferenceDensity ref = reference_density(3, 0.01, radii(4.5, 4.5, 4.5));
  expect_rel_near(ref.n0_number_density, brute_force(3, 0.01, 4.5).n0);
  expect_rel_near(ref.lambda, brute_force(3, 0.01, 4.5).lambda);
}

TEST(ReferenceDensity, LambdaOverSpacingSquaredIsIndependentOfSpacing) {
  const KernelRadii r;  // defaults 2.1, 2.1, 3.1
  for (int d : {2, 3}) {
    const ReferenceDensity unit = reference_density(d, 1.0, r);
    for (double l0 : {0.1, 0.0137, 2.5e-5, 42.0}) {
      const ReferenceDensity ref = reference_density(d, l0, r);
      expect_rel_near(ref.lambda / (l0 * l0), unit.lambda);
      expect_rel_near(ref.n0_number_density, unit.n0_number_density);
      expect_rel_near(ref.n0_laplacian, unit.n0_laplacian);
    }
  }
}

TEST(ReferenceDensity, RejectsBadInput) {
  EXPECT_THROW(reference_density(1, 1.0, KernelRadii{}), std::invalid_argument);
  EXPECT_THROW(reference_density(2, 0.0, KernelRadii{}), std::invalid_argument);
  EXPECT_THROW(reference_density(3, -1.0, KernelRadii{}), std::invalid_argument);
}

}  // namespace
}  // namespace mps
