// The viscoelastic constitutive models (Eq. 35-37) alone, in homogeneous flows, against closed
// forms of the upper-convected Maxwell model and of Giesekus' steady shear (Bird, Armstrong &
// Hassager, Dynamics of Polymeric Liquids, vol. 1), against the component equations of Eq. 35 and
// 36 integrated here on their own, and against their limits: Giesekus with alpha -> 0 and Larson
// with zeta -> 0 are UCM. RK4 with 2000 steps per 2 relaxation times has a truncation error of
// order (dt/lambda)^4 ~ 1e-12, so the closed forms are met to 1e-8 relative.
#include "mps_sim/effects/viscoelastic/constitutive_model.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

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

// ---- Giesekus (Eq. 35) and Larson (Eq. 36) against answers written here, not taken from the
// engine. Simple shear u_x = g y. Component by component, with G = mu0 / lambda and
// (L tau + tau L^T) = [[2 g txy, g tyy, 0], [g tyy, 0, 0], [0, 0, 0]] (Eq. 37):
//   Giesekus: d txx/dt = 2 g txy - (txx + a/G (txx^2 + txy^2)) / lambda
//             d txy/dt = g tyy + (mu0 g - txy - a/G (txx txy + txy tyy)) / lambda
//             d tyy/dt = -(tyy + a/G (txy^2 + tyy^2)) / lambda,   tzz = 0
//   Larson, with q = 2 zeta lambda / (3 Gl) (D : tau) and D : tau = g txy:
//             d txx/dt = 2 g txy - (txx + q (txx + Gl)) / lambda
//             d txy/dt = g tyy + (mu0 g - txy - q txy) / lambda
//             d tyy/dt = d tzz/dt = -(tyy + q (tyy + Gl)) / lambda
// (Gl is Larson's own modulus G of Eq. 36, a separate parameter.) These are integrated below by
// an RK4 of the four components at a quarter of the engine's step; the engine's rk4_step at
// dt = 1e-3 s = lambda / 500 has a truncation error near 1e-12 relative, so both agree to 1e-8
// unless a coefficient of Eq. 35 or 36 is wrong (a 1 % error in alpha or zeta moves the shear
// stress by 0.1-1 %).

constexpr double kDt = 1e-3;

struct Shear4 {  // txx, txy, tyy, tzz
  double xx = 0, xy = 0, yy = 0, zz = 0;
  Shear4 operator+(const Shear4& o) const { return {xx + o.xx, xy + o.xy, yy + o.yy, zz + o.zz}; }
  Shear4 operator*(double s) const { return {s * xx, s * xy, s * yy, s * zz}; }
};

Shear4 giesekus_shear_rate(const Shear4& t, double alpha, double g) {
  const double G = kMu0 / kLambda, a = alpha / G;
  return {2 * g * t.xy - (t.xx + a * (t.xx * t.xx + t.xy * t.xy)) / kLambda,
          g * t.yy + (kMu0 * g - t.xy - a * (t.xx * t.xy + t.xy * t.yy)) / kLambda,
          -(t.yy + a * (t.xy * t.xy + t.yy * t.yy)) / kLambda, -(t.zz + a * t.zz * t.zz) / kLambda};
}

Shear4 larson_shear_rate(const Shear4& t, double zeta, double Gl, double g) {
  const double q = 2 * zeta * kLambda / (3 * Gl) * g * t.xy;
  return {2 * g * t.xy - (t.xx + q * (t.xx + Gl)) / kLambda,
          g * t.yy + (kMu0 * g - t.xy - q * t.xy) / kLambda, -(t.yy + q * (t.yy + Gl)) / kLambda,
          -(t.zz + q * (t.zz + Gl)) / kLambda};
}

template <class Rate>
Shear4 rk4_components(const Rate& f, Shear4 t, double dt, int steps) {
  for (int k = 0; k < steps; ++k) {
    const Shear4 k1 = f(t), k2 = f(t + k1 * (0.5 * dt)), k3 = f(t + k2 * (0.5 * dt)),
                 k4 = f(t + k3 * dt);
    t = t + (k1 + k2 * 2.0 + k3 * 2.0 + k4) * (dt / 6.0);
  }
  return t;
}

void expect_same_stress(const Mat3& engine, const Shear4& ref, const std::string& what) {
  const double scale = std::abs(ref.xx) + std::abs(ref.xy) + std::abs(ref.yy);
  EXPECT_NEAR(engine(0, 0), ref.xx, 1e-8 * scale) << what;
  EXPECT_NEAR(engine(0, 1), ref.xy, 1e-8 * scale) << what;
  EXPECT_NEAR(engine(1, 0), ref.xy, 1e-8 * scale) << what;
  EXPECT_NEAR(engine(1, 1), ref.yy, 1e-8 * scale) << what;
  EXPECT_NEAR(engine(2, 2), ref.zz, 1e-8 * scale) << what;
}

// Steady simple shear of the Giesekus model in closed form (Giesekus 1982; Bird, Armstrong &
// Hassager, Dynamics of Polymeric Liquids vol. 1, 2nd ed., 1987, the Giesekus model's steady
// shear functions), with Wi = lambda g:
//   chi^2 = (sqrt(1 + 16 a (1 - a) Wi^2) - 1) / (8 a (1 - a) Wi^2),
//   f = (1 - chi) / (1 + (1 - 2 a) chi),
//   eta / mu0 = (1 - f)^2 / (1 + (1 - 2 a) f),
//   N1 = Psi1 g^2 = 2 mu0 f (1 - a f) / (lambda a (1 - f)),
//   tyy = -G f (the second normal stress difference, Psi2 = -mu0 lambda f / Wi^2).
struct SteadyShear {
  double txy, n1, tyy;
};
SteadyShear giesekus_steady_shear(double a, double g) {
  const double wi = kLambda * g;
  const double chi =
      std::sqrt((std::sqrt(1 + 16 * a * (1 - a) * wi * wi) - 1) / (8 * a * (1 - a) * wi * wi));
  const double f = (1 - chi) / (1 + (1 - 2 * a) * chi);
  const double eta = kMu0 * (1 - f) * (1 - f) / (1 + (1 - 2 * a) * f);
  return {eta * g, 2 * kMu0 * f * (1 - a * f) / (kLambda * a * (1 - f)), -kMu0 / kLambda * f};
}

TEST(Giesekus, SteadyShearMatchesClosedForm) {
  // Four points: shear-thinning from mild (Wi 1, 16 % below mu0 g at alpha 0.3) to strong (Wi 10).
  for (const double a : {0.1, 0.3}) {
    for (const double g : {2.0, 20.0}) {
      const SteadyShear exact = giesekus_steady_shear(a, g);
      // 40 relaxation times: the start-up transient is below 1e-15 of the steady stress.
      const Mat3 tau = homogeneous_stress(GiesekusModel(kLambda, a, kMu0), shear(g), 20.0, 20000);
      const std::string at = "alpha " + std::to_string(a) + ", rate " + std::to_string(g);
      EXPECT_NEAR(tau(0, 1), exact.txy, 1e-8 * exact.txy) << at;
      EXPECT_NEAR(tau(0, 0) - tau(1, 1), exact.n1, 1e-8 * exact.n1) << at;
      EXPECT_NEAR(tau(1, 1), exact.tyy, 1e-8 * std::abs(exact.tyy)) << at;
      EXPECT_NEAR(tau(2, 2), 0.0, 1e-12) << at;
      EXPECT_LT(exact.txy, kMu0 * g) << "shear-thinning, " << at;
    }
  }
}

TEST(Giesekus, StartUpShearOvershootsAsTheComponentOdeSays) {
  // Start-up of shear at Wi = 3, alpha = 0.3: the shear stress overshoots its steady value by
  // 27 % at t = 0.46 s (the independent integration) before settling to the closed form.
  const double a = 0.3, g = 6.0;
  const GiesekusModel model(kLambda, a, kMu0);
  const auto rate = [&](const Shear4& t) { return giesekus_shear_rate(t, a, g); };
  Mat3 tau = Mat3::Zero();
  Shear4 ref;
  double peak = 0.0, peak_ref = 0.0, t_peak = 0.0, t_peak_ref = 0.0;
  for (int k = 1; k <= 3000; ++k) {
    tau = rk4_step(model, tau, shear(g), kDt);
    ref = rk4_components(rate, ref, kDt / 4, 4);
    if (k % 250 == 0) expect_same_stress(tau, ref, "t = " + std::to_string(k * kDt));
    if (tau(0, 1) > peak) peak = tau(0, 1), t_peak = k * kDt;
    if (ref.xy > peak_ref) peak_ref = ref.xy, t_peak_ref = k * kDt;
  }
  const double steady = giesekus_steady_shear(a, g).txy;
  EXPECT_NEAR(peak, peak_ref, 1e-8 * peak_ref);
  EXPECT_EQ(t_peak, t_peak_ref);
  EXPECT_GT(peak, 1.2 * steady) << "the start-up overshoot";
  EXPECT_NEAR(t_peak, 0.461, 2 * kDt);
  EXPECT_NEAR(tau(0, 1), steady, 1e-3 * steady) << "settled after 6 relaxation times";
}

TEST(Larson, StartUpShearMatchesTheComponentOde) {
  // zeta 0.3 and 1, Larson's G equal to mu0 / lambda and half of it: the overshoot (10 % at
  // zeta 0.3, Wi 3; 61 % at zeta 1, Wi 10) and the approach to the steady state.
  struct Case {
    double zeta, Gl, g;
  };
  for (const Case c : {Case{0.3, kMu0 / kLambda, 6.0}, Case{0.3, 0.5 * kMu0 / kLambda, 6.0},
                       Case{1.0, kMu0 / kLambda, 20.0}}) {
    const LarsonModel model(kLambda, c.zeta, c.Gl, kMu0);
    const auto rate = [&](const Shear4& t) { return larson_shear_rate(t, c.zeta, c.Gl, c.g); };
    Mat3 tau = Mat3::Zero();
    Shear4 ref;
    for (int k = 1; k <= 3000; ++k) {
      tau = rk4_step(model, tau, shear(c.g), kDt);
      ref = rk4_components(rate, ref, kDt / 4, 4);
      if (k % 250 == 0) {
        expect_same_stress(tau, ref,
                           "zeta " + std::to_string(c.zeta) + ", G " + std::to_string(c.Gl) +
                               ", t = " + std::to_string(k * kDt));
      }
    }
  }
}

TEST(Larson, SteadyShearSolvesItsAlgebraicEquations) {
  // Steady shear of Eq. 36: with q = c txy, c = 2 zeta lambda g / (3 Gl), the yy and xy
  // components give tyy = tzz = -q Gl / (1 + q) and txy (1 + q) = mu0 g + lambda g tyy, one
  // equation in txy with a single root in (0, mu0 g), found here by bisection; then
  // txx = (2 lambda g txy - q Gl) / (1 + q).
  for (const double zeta : {0.1, 0.3, 1.0}) {
    const double g = 6.0, Gl = kMu0 / kLambda, c = 2 * zeta * kLambda * g / (3 * Gl);
    const auto residual = [&](double s) {
      return s * (1 + c * s) - kMu0 * g + kLambda * g * c * s * Gl / (1 + c * s);
    };
    double lo = 0.0, hi = kMu0 * g;
    for (int k = 0; k < 200; ++k) (residual(0.5 * (lo + hi)) > 0 ? hi : lo) = 0.5 * (lo + hi);
    const double txy = 0.5 * (lo + hi), q = c * txy;
    const double tyy = -q * Gl / (1 + q), txx = (2 * kLambda * g * txy - q * Gl) / (1 + q);
    const Mat3 tau =
        homogeneous_stress(LarsonModel(kLambda, zeta, Gl, kMu0), shear(g), 20.0, 20000);
    const std::string at = "zeta " + std::to_string(zeta);
    EXPECT_NEAR(tau(0, 1), txy, 1e-8 * txy) << at;
    EXPECT_NEAR(tau(0, 0), txx, 1e-8 * txx) << at;
    EXPECT_NEAR(tau(1, 1), tyy, 1e-8 * std::abs(tyy)) << at;
    EXPECT_NEAR(tau(2, 2), tyy, 1e-8 * std::abs(tyy)) << at;
    EXPECT_LT(txy, kMu0 * g) << "shear-thinning, " << at;
  }
}

TEST(Larson, StartUpExtensionMatchesTheComponentOde) {
  // Uniaxial extension L = r diag(1, -1/2, -1/2): D : tau = r (txx - (tyy + tzz) / 2), so with
  // tyy = tzz = t2 and q = 2 zeta lambda / (3 Gl) r (txx - t2):
  //   d txx/dt = 2 r txx + (2 mu0 r - txx - q (txx + Gl)) / lambda
  //   d t2/dt  = -r t2 + (-mu0 r - t2 - q (t2 + Gl)) / lambda.
  // At Wi = lambda r = 2 (beyond UCM's blow-up at 1/2) the Larson term keeps the stress bounded.
  const double zeta = 0.3, Gl = kMu0 / kLambda, r = 4.0;
  const LarsonModel model(kLambda, zeta, Gl, kMu0);
  const auto rate = [&](const Shear4& t) {  // xx and yy used; xy, zz stay 0
    const double q = 2 * zeta * kLambda / (3 * Gl) * r * (t.xx - t.yy);
    return Shear4{2 * r * t.xx + (2 * kMu0 * r - t.xx - q * (t.xx + Gl)) / kLambda, 0.0,
                  -r * t.yy + (-kMu0 * r - t.yy - q * (t.yy + Gl)) / kLambda, 0.0};
  };
  Mat3 tau = Mat3::Zero();
  Shear4 ref;
  for (int k = 1; k <= 4000; ++k) {
    tau = rk4_step(model, tau, extension(r), kDt);
    ref = rk4_components(rate, ref, kDt / 4, 4);
    if (k % 500 == 0) {
      const std::string at = "t = " + std::to_string(k * kDt);
      EXPECT_NEAR(tau(0, 0), ref.xx, 1e-8 * std::abs(ref.xx)) << at;
      EXPECT_NEAR(tau(1, 1), ref.yy, 1e-8 * std::abs(ref.xx)) << at;
      EXPECT_NEAR(tau(2, 2), ref.yy, 1e-8 * std::abs(ref.xx)) << at;
    }
  }
  EXPECT_TRUE(tau.allFinite());
  EXPECT_LT(tau(0, 0), 1e3 * kMu0 * r) << "bounded where UCM's diverges";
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
