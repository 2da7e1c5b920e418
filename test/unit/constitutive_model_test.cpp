// The viscoelastic constitutive models (Eq. 35-37) alone, in homogeneous flows, against closed
// forms of the upper-convected Maxwell model (Bird, Armstrong & Hassager, Dynamics of Polymeric
// Liquids, vol. 1) and against their own limits: Giesekus with alpha -> 0 and Larson with
// zeta -> 0 are UCM. RK4 with 2000 steps per 2 relaxation times has a truncation error of order
// (dt/lambda)^4 ~ 1e-12, so the closed forms are met to 1e-8 relative.
#include "mps_sim/effects/viscoelastic/constitutive_model.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace mps {
namespace {

constexpr double kLambda = 0.5, kMu0 = 2.0;

Mat3 shear(double rate) {
  Mat3 L = Mat3::Zero();
  L(0, 1) = rate;  // u_x = rate * y
  return L;
}

Mat3 extension(double rate) {  // uniaxial along x, incompressible
  Mat3 L = Mat3::Zero();
  L(0, 0) = rate;
  L(1, 1) = L(2, 2) = -0.5 * rate;
  return L;
}

TEST(UpperConvectedMaxwell, StartUpShearMatchesClosedForm) {
  const UpperConvectedMaxwell ucm(kLambda, kMu0);
  const double g = 3.0, t = 1.0;
  const Mat3 tau = homogeneous_stress(ucm, shear(g), t, 2000);
  const double e = std::exp(-t / kLambda);
  const double txy = kMu0 * g * (1.0 - e);
  const double n1 = 2.0 * kMu0 * kLambda * g * g * (1.0 - e * (1.0 + t / kLambda));
  EXPECT_NEAR(tau(0, 1), txy, 1e-8 * std::abs(txy));
  EXPECT_NEAR(tau(0, 0) - tau(1, 1), n1, 1e-8 * std::abs(n1));
  EXPECT_NEAR(tau(1, 1), 0.0, 1e-12);  // UCM: no second normal stress difference
  EXPECT_NEAR(tau(0, 1), tau(1, 0), 1e-12);
}

TEST(UpperConvectedMaxwell, StartUpExtensionMatchesClosedForm) {
  const UpperConvectedMaxwell ucm(kLambda, kMu0);
  const double r = 0.6, t = 1.0;  // Weissenberg lambda * rate = 0.3 < 1/2: bounded stress
  const Mat3 tau = homogeneous_stress(ucm, extension(r), t, 2000);
  const double a = 1.0 - 2.0 * kLambda * r, b = 1.0 + kLambda * r;
  const double txx = 2.0 * kMu0 * r / a * (1.0 - std::exp(-a * t / kLambda));
  const double tyy = -kMu0 * r / b * (1.0 - std::exp(-b * t / kLambda));
  EXPECT_NEAR(tau(0, 0), txx, 1e-8 * std::abs(txx));
  EXPECT_NEAR(tau(1, 1), tyy, 1e-8 * std::abs(tyy));
  EXPECT_NEAR(tau(2, 2), tyy, 1e-8 * std::abs(tyy));
}

TEST(ConstitutiveLimits, GiesekusAndLarsonReduceToUcm) {
  const UpperConvectedMaxwell ucm(kLambda, kMu0);
  const GiesekusModel giesekus(kLambda, 0.0, kMu0);
  const LarsonModel larson(kLambda, 0.0, 1.0, kMu0);
  for (const Mat3& L : {shear(3.0), extension(0.6)}) {
    const Mat3 ref = homogeneous_stress(ucm, L, 1.0, 1000);
    EXPECT_LT((homogeneous_stress(giesekus, L, 1.0, 1000) - ref).norm(), 1e-12 * ref.norm());
    EXPECT_LT((homogeneous_stress(larson, L, 1.0, 1000) - ref).norm(), 1e-12 * ref.norm());
  }
}

TEST(PhanThienTanner, ReducesToUcmAndMatchesItsSteadyShear) {
  // epsilon -> 0 is UCM.
  const UpperConvectedMaxwell ucm(kLambda, kMu0);
  const PhanThienTannerModel ptt0(kLambda, 0.0, kMu0);
  for (const Mat3& L : {shear(3.0), extension(0.6)}) {
    const Mat3 ref = homogeneous_stress(ucm, L, 1.0, 1000);
    EXPECT_LT((homogeneous_stress(ptt0, L, 1.0, 1000) - ref).norm(), 1e-12 * ref.norm());
  }
  // Steady simple shear of the linear PTT model (xi = 0): tau_xy = mu0 g / f,
  // tau_xx = 2 mu0 lambda g^2 / f^2, tau_yy = 0, with f the root > 1 of
  // f^3 - f^2 - 2 epsilon (lambda g)^2 = 0 (from f = 1 + epsilon lambda tau_xx / mu0), found here
  // by Newton's method: an answer independent of the ODE integration.
  const double eps = 0.25, g = 6.0, wi = kLambda * g;
  double f = 2.0;
  for (int k = 0; k < 50; ++k) f -= (f * f * f - f * f - 2 * eps * wi * wi) / (3 * f * f - 2 * f);
  const Mat3 steady =
      homogeneous_stress(PhanThienTannerModel(kLambda, eps, kMu0), shear(g), 20.0, 40000);
  EXPECT_NEAR(steady(0, 1), kMu0 * g / f, 1e-6 * kMu0 * g);
  EXPECT_NEAR(steady(0, 0), 2 * kMu0 * kLambda * g * g / (f * f), 1e-6 * kMu0 * kLambda * g * g);
  EXPECT_NEAR(steady(1, 1), 0.0, 1e-9);
}

TEST(ConstitutiveLimits, ExtensionalHardeningOrdersTheModels) {
  // Steady uniaxial extension at Weissenberg number 2 (beyond UCM's 0.5 blow-up): the first
  // normal stress difference of PTT (epsilon 0.01) exceeds Giesekus' (alpha 0.1), which is what
  // lets a PTT thread spin longer.
  const double rate = 4.0;
  const Mat3 gie =
      homogeneous_stress(GiesekusModel(kLambda, 0.1, kMu0), extension(rate), 10.0, 40000);
  const Mat3 ptt =
      homogeneous_stress(PhanThienTannerModel(kLambda, 0.01, kMu0), extension(rate), 10.0, 40000);
  EXPECT_GT(ptt(0, 0) - ptt(1, 1), 2.0 * (gie(0, 0) - gie(1, 1)));
}

TEST(ConstitutiveLimits, NonlinearTermsThinTheShearStress) {
  // Giesekus (alpha > 0) and Larson (zeta > 0) shear-thin: at a Weissenberg number of 3 their
  // steady shear stress lies below UCM's mu0 * rate, and Giesekus has a negative second normal
  // stress difference (tau_yy < 0), which UCM lacks.
  const double g = 6.0;
  const Mat3 ucm = homogeneous_stress(UpperConvectedMaxwell(kLambda, kMu0), shear(g), 10.0, 20000);
  const Mat3 gie = homogeneous_stress(GiesekusModel(kLambda, 0.3, kMu0), shear(g), 10.0, 20000);
  const Mat3 lar =
      homogeneous_stress(LarsonModel(kLambda, 0.3, kMu0 / kLambda, kMu0), shear(g), 10.0, 20000);
  EXPECT_NEAR(ucm(0, 1), kMu0 * g, 1e-6 * kMu0 * g);
  EXPECT_LT(gie(0, 1), 0.9 * ucm(0, 1));
  EXPECT_LT(lar(0, 1), ucm(0, 1));
  EXPECT_LT(gie(1, 1), 0.0);
}

TEST(Rk4, IsFourthOrder) {
  // Halving the step divides the error against a fine reference by about 2^4 = 16.
  const GiesekusModel m(kLambda, 0.3, kMu0);
  const Mat3 ref = homogeneous_stress(m, shear(6.0), 1.0, 64000);
  const double e1 = (homogeneous_stress(m, shear(6.0), 1.0, 100) - ref).norm();
  const double e2 = (homogeneous_stress(m, shear(6.0), 1.0, 200) - ref).norm();
  EXPECT_GT(e1 / e2, 12.0);
  EXPECT_LT(e1 / e2, 20.0);
}

}  // namespace
}  // namespace mps
