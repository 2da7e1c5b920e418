// The polymer stress beside walls: start-up plane Poiseuille flow of a viscoelastic fluid between
// fixed walls (config/scenes/viscoelastic_channel_2d.yaml through the overrides of
// OldroydBChannel::scene_overrides: h = 10 mm, 20 particle rows at l0 = 1 mm, periodic in x,
// rho = 1000 kg/m^3, g = 0.2 m/s^2, solvent mu_s = 0.1 Pa s, polymer mu_p = 0.9 Pa s,
// lambda = 0.5 s, no particle shifting, no jitter), run for 4 s.
// Independent answers:
//  - Oldroyd-B (UCM polymer + the solvent): the exact series of Waters & King (1970) for the
//    start-up (app/oldroyd_b_channel.hpp, itself checked against a finite-difference
//    integration in unit_oldroyd_b_channel_series); steady state the Newtonian profile of
//    mu0 = mu_s + mu_p, mean rho g h^2 / (3 mu0) = 6.667 mm/s, and N1 = 2 lambda mu_p gamma^2 at
//    the wall, gamma = rho g h / mu0 = 2 1/s: 3.6 Pa;
//  - Giesekus (alpha = 0.3, the same lambda and mu_p): the steady profile from the local shear
//    relation, mu_s gamma + tau_xy(gamma) = rho g |y| solved for gamma at each y, with Giesekus'
//    closed-form steady shear stress (Bird, Armstrong & Hassager 1987, Dynamics of Polymeric
//    Liquids vol. 1; checked here against the model's steady equations), integrated by Simpson's
//    rule. The shear-thinning polymer flows 48 % faster than Oldroyd-B's.
// What is asserted, with its error budget and what was measured (one thread):
//  - Steady mean velocity (average over t in [3, 4] s against the series' average over the
//    same samples): spacing error +0.9 % at l0 = 1 mm (stress), falling with l0 (+2.7 / +0.9 /
//    +0.3 % at 2 / 1 / 0.5 mm, validation_long_viscoelastic_channel), time error below 0.01 %
//    (+0.815 % at dt = 5e-4 s against +0.816 % at 1 ms), the series' own error below 1e-6, the
//    sliding rows' wobble +-0.5 % averaged out over the window: measured +0.81 % in both
//    formulations; tolerance 2 %.
//  - N1 at the walls (time-averaged, extrapolated from the two rows nearest each wall): twice
//    the shear rate's error (~1 %), the extrapolation's 0.75 (l0 / h)^2 = 0.75 %: measured
//    -0.36 % (3.587 Pa); tolerance 5 %.
//  - Start-up: the overshoot (the largest mean velocity, 19.71 mm/s at 0.230 s) and its time,
//    and the time of the following undershoot (2.1 mm/s at 0.702 s), each found by a parabola
//    through the samples (every 5 ms) around the extreme, the same for the series: spacing error
//    ~1 % (as steady), time error 0.2 % (dt = 0.5 ms moves the history by at most 0.22 % of the
//    overshoot), sampling error below 0.1 %: measured +0.86 % (19.88 mm/s), +0.77 % (0.2319 s)
//    and +0.36 % (0.7048 s); tolerance 5 %. The whole history stays within 3 % of the
//    overshoot (measured 1.1 %).
//  - Both formulations (stress, log_conformation) alike (the same ODE in other variables).
//  - The scene's own numerics (log_conformation, Fickian shifting A = 0.1 on a lattice jittered
//    by 0.02 l0): steady mean measured +0.96 %, tolerance 2 %. Its start-up is damped by the
//    shifting (overshoot measured 18.6 mm/s, -5.5 %; the undershoot +33 % at 0.75 s: on a
//    jittered, sheared lattice the shifts scramble the rows, 0.16 l0 rms off them at 0.2 s), so
//    only the steady state is asserted there.
//  - Giesekus steady mean: measured +1.02 % at l0 = 1 mm and +1.00 % at 0.5 mm: not a spacing
//    error but the pressure that balances Giesekus' second normal stress difference (tau_yy
//    varies across the channel, and so does p): the MPS pressure gradient of a p(y) on the
//    sheared lattice has a small component along the flow (+1.7 % with the plain gradient
//    instead of the minimum form); the reference's own error is below 1e-5 (2000 Simpson
//    intervals, bisection to 1e-12): tolerance 3 %.
// With walls that carry no polymer stress into div tau (tau_j = tau_i), the walls' own velocity
// in the velocity gradient instead of the no-slip mirror, and the plain operators, this channel
// flows 19-31 % too fast at l0 = 1 mm (12 % at 0.5 mm), as if the polymer were that much less
// viscous.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "viscoelastic_channel_run.hpp"

namespace {

using mps::test::ChannelRun;

const mps::OldroydBChannel kChannel;
constexpr double kL0 = 0.001;

// The extreme (largest, or smallest) of u over t in [from, to], refined by a parabola through the
// sample at the extreme and its two neighbours: its time and value.
struct Extreme {
  double t = NAN, u = NAN;
};
Extreme extreme(const std::vector<double>& t, const std::vector<double>& u, double from, double to,
                bool largest) {
  std::size_t best = 0;
  bool found = false;
  for (std::size_t k = 1; k + 1 < t.size(); ++k) {
    if (t[k] < from || t[k] > to) continue;
    if (!found || (largest ? u[k] > u[best] : u[k] < u[best])) best = k, found = true;
  }
  if (!found) return {};
  const double h = t[best + 1] - t[best];  // the samples are evenly spaced
  const double a = u[best - 1], b = u[best], c = u[best + 1];
  const double shift = 0.5 * (a - c) / (a - 2.0 * b + c);  // in samples
  return {t[best] + shift * h, b - 0.25 * (a - c) * shift};
}

class OldroydBChannelFlow : public ::testing::TestWithParam<std::string> {};

TEST_P(OldroydBChannelFlow, StartUpAndSteadyStateAtTwentyParticlesAcross) {
  const ChannelRun run =
      mps::test::run_channel(kChannel, kL0, {"effects[2].formulation=" + GetParam()});
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  const std::vector<double> exact = mps::test::exact_mean_velocity(kChannel, run.t);

  const double steady = mps::test::steady_window_average(run.t, exact);
  const double steady_error = run.steady_mean / steady - 1.0;
  const double n1 = kChannel.first_normal_stress_difference(kChannel.wall_shear_rate());
  const double n1_error = run.wall_n1 / n1 - 1.0;
  std::printf(
      "%s: steady mean %.4f mm/s (exact %.4f, %+.2f %%), N1 at the walls %.4f Pa (exact "
      "%.4f, %+.2f %%); %.1f s of stepping\n",
      GetParam().c_str(), 1e3 * run.steady_mean, 1e3 * steady, 100 * steady_error, run.wall_n1, n1,
      100 * n1_error, run.wall_seconds);
  EXPECT_LT(std::abs(steady_error), 0.02);
  EXPECT_LT(std::abs(n1_error), 0.05);

  const Extreme peak = extreme(run.t, run.mean_u, 0.1, 0.4, true);
  const Extreme peak_exact = extreme(run.t, exact, 0.1, 0.4, true);
  const Extreme dip = extreme(run.t, run.mean_u, 0.4, 1.0, false);
  const Extreme dip_exact = extreme(run.t, exact, 0.4, 1.0, false);
  double worst = 0.0;
  for (std::size_t k = 0; k < run.t.size(); ++k) {
    worst = std::max(worst, std::abs(run.mean_u[k] - exact[k]));
  }
  std::printf(
      "  overshoot %.4f mm/s at %.4f s (exact %.4f at %.4f: %+.2f %%, %+.2f %%); "
      "undershoot at %.4f s (exact %.4f: %+.2f %%); largest |u - exact| %.2f %% of the "
      "overshoot\n",
      1e3 * peak.u, peak.t, 1e3 * peak_exact.u, peak_exact.t, 100 * (peak.u / peak_exact.u - 1),
      100 * (peak.t / peak_exact.t - 1), dip.t, dip_exact.t, 100 * (dip.t / dip_exact.t - 1),
      100 * worst / peak_exact.u);
  EXPECT_NEAR(peak.u, peak_exact.u, 0.05 * peak_exact.u);
  EXPECT_NEAR(peak.t, peak_exact.t, 0.05 * peak_exact.t);
  EXPECT_NEAR(dip.t, dip_exact.t, 0.05 * dip_exact.t);
  EXPECT_LT(worst, 0.03 * peak_exact.u);
}

INSTANTIATE_TEST_SUITE_P(Formulation, OldroydBChannelFlow,
                         ::testing::Values("stress", "log_conformation"));

TEST(OldroydBChannelFlow, TheScenesShiftingKeepsTheSteadyFlow) {
  const ChannelRun run =
      mps::test::run_channel(kChannel, kL0,
                             {"effects[2].formulation=log_conformation", "shifting.method=fickian",
                              "shifting.coefficient=0.1", "bodies[0].jitter=0.02"});
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  const double steady =
      mps::test::steady_window_average(run.t, mps::test::exact_mean_velocity(kChannel, run.t));
  const Extreme peak = extreme(run.t, run.mean_u, 0.1, 0.4, true);
  std::printf(
      "shifting: steady mean %.4f mm/s (exact %.4f, %+.2f %%); overshoot %.4f mm/s "
      "(exact %.4f)\n",
      1e3 * run.steady_mean, 1e3 * steady, 100 * (run.steady_mean / steady - 1), 1e3 * peak.u,
      1e3 * kChannel.mean_velocity(peak.t));
  EXPECT_NEAR(run.steady_mean, steady, 0.02 * steady);
}

// ---- Giesekus -----------------------------------------------------------------------------------

constexpr double kAlpha = 0.3;

// Giesekus' steady shear stress at shear rate gamma (Bird, Armstrong & Hassager 1987):
// tau_xy = mu_p gamma (1 - f)^2 / (1 + (1 - 2 alpha) f), f = (1 - chi) / (1 + (1 - 2 alpha) chi),
// chi^2 = (sqrt(1 + 16 alpha (1 - alpha) Wi^2) - 1) / (8 alpha (1 - alpha) Wi^2), Wi = lambda
// gamma; with tau_yy = -mu_p f / lambda (the same reference's N2 = tau_yy - tau_zz) and tau_xx from
// the xx equation.
struct GiesekusShear {
  double xy, xx, yy;
};
GiesekusShear giesekus_steady_shear(double gamma) {
  const double mu = kChannel.polymer_viscosity, lambda = kChannel.lambda, a = kAlpha;
  const double wi = lambda * gamma;
  if (wi < 1e-9) return {mu * gamma, 2.0 * lambda * mu * gamma * gamma, 0.0};
  const double chi2 =
      (std::sqrt(1.0 + 16.0 * a * (1.0 - a) * wi * wi) - 1.0) / (8.0 * a * (1.0 - a) * wi * wi);
  const double chi = std::sqrt(chi2);
  const double f = (1.0 - chi) / (1.0 + (1.0 - 2.0 * a) * chi);
  const double xy = mu * gamma * (1.0 - f) * (1.0 - f) / (1.0 + (1.0 - 2.0 * a) * f);
  const double yy = -mu / lambda * f;
  // xx from 0 = tau_xx - 2 lambda gamma tau_xy + (alpha lambda / mu)(tau_xx^2 + tau_xy^2): the
  // root that tends to UCM's 2 lambda mu gamma^2 as alpha -> 0.
  const double k = a * lambda / mu;
  const double c = k * xy * xy - 2.0 * lambda * gamma * xy;
  const double xx = -2.0 * c / (1.0 + std::sqrt(1.0 - 4.0 * k * c));
  return {xy, xx, yy};
}

// The steady Giesekus equations in simple shear u = (gamma y, 0), tau + lambda tau^ +
// (alpha lambda / mu_p) tau.tau = 2 mu_p D with tau^ = -(L tau + tau L^T): the residuals of
// the xy and yy components (the xx one holds by construction above).
TEST(GiesekusChannelFlow, TheClosedFormSolvesTheSteadyShearEquations) {
  const double mu = kChannel.polymer_viscosity, lambda = kChannel.lambda, k = kAlpha * lambda / mu;
  for (const double gamma : {0.1, 1.0, 2.0, 5.0, 20.0}) {
    const GiesekusShear s = giesekus_steady_shear(gamma);
    const double xx = s.xx - 2.0 * lambda * gamma * s.xy + k * (s.xx * s.xx + s.xy * s.xy);
    const double xy = s.xy - lambda * gamma * s.yy + k * s.xy * (s.xx + s.yy) - mu * gamma;
    const double yy = s.yy + k * (s.xy * s.xy + s.yy * s.yy);
    EXPECT_NEAR(xx, 0.0, 1e-10 * mu * gamma) << "gamma " << gamma;
    EXPECT_NEAR(xy, 0.0, 1e-10 * mu * gamma) << "gamma " << gamma;
    EXPECT_NEAR(yy, 0.0, 1e-10 * mu * gamma) << "gamma " << gamma;
  }
}

// The steady mean velocity: mu_s gamma + tau_xy(gamma) = rho g y (y from the centre) for the
// shear rate at each y (bisection; the left side grows with gamma for alpha <= 1/2), and the
// mean (1/h) int_0^h u dy = (1/h) int_0^h y gamma(y) dy (by parts, u(h) = 0), by Simpson's rule.
double giesekus_steady_mean_velocity() {
  const double h = kChannel.half_width, rho_g = kChannel.density * kChannel.body_force;
  const auto shear_rate = [&](double y) {
    double lo = 0.0, hi = rho_g * y / kChannel.solvent_viscosity;  // the solvent alone
    for (int it = 0; it < 200 && hi - lo > 1e-12 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      const double stress = kChannel.solvent_viscosity * mid + giesekus_steady_shear(mid).xy;
      (stress < rho_g * y ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  };
  constexpr int kIntervals = 2000;
  double sum = 0.0;
  for (int k = 0; k <= kIntervals; ++k) {
    const double y = h * k / kIntervals;
    const double weight = (k == 0 || k == kIntervals) ? 1.0 : (k % 2 ? 4.0 : 2.0);
    sum += weight * y * shear_rate(y);
  }
  return sum * (h / kIntervals) / 3.0 / h;
}

TEST(GiesekusChannelFlow, SteadyMeanFollowsTheLocalShearRelation) {
  const double exact = giesekus_steady_mean_velocity();
  const ChannelRun run = mps::test::run_channel(
      kChannel, kL0,
      {"effects[2].model=giesekus", "effects[2].alpha=" + std::to_string(kAlpha),
       "effects[2].formulation=stress"});
  ASSERT_TRUE(run.failure.empty()) << run.failure;
  std::printf("giesekus: steady mean %.4f mm/s (semi-analytic %.4f, %+.2f %%; Oldroyd-B %.4f)\n",
              1e3 * run.steady_mean, 1e3 * exact, 100 * (run.steady_mean / exact - 1),
              1e3 * kChannel.steady_mean_velocity());
  EXPECT_NEAR(run.steady_mean, exact, 0.03 * exact);
}

}  // namespace
