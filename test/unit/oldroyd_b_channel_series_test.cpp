// The exact start-up series of an Oldroyd-B channel flow (app/oldroyd_b_channel.hpp,
// Waters & King 1970) against an independent 1D finite-difference integration of the same
// first-order system,
//     rho u_t = rho g + mu_s u_yy + d tau / dy,    lambda tau_t = mu_p u_y - tau,
// u on 200 cells across (-h, h), tau on their faces, u = 0 on the walls (a ghost cell mirrors
// u), explicit Euler with dt = 0.2 dy^2 / nu_s. The FD mean velocity's error is second order in
// dy (~ (dy / h)^2 = 1e-4 relative) and first order in dt (dt = 2e-5 s against the fastest time
// scale of the resolved modes, ~1e-4 s: ~1e-4 of the peak); tolerance 1e-3 of the peak mean
// velocity, at times spanning the overshoot, the undershoot and the second swing. The parameters
// are those of the validation channel (l0-independent): h = 10 mm, rho = 1000 kg/m^3,
// g = 0.2 m/s^2, mu_s = 0.1 Pa s, mu_p = 0.9 Pa s, lambda = 0.5 s.
// Also: the series starts with the acceleration g (the second initial condition) and tends to
// the steady Newtonian profile of mu0 = mu_s + mu_p.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include "mps_sim/app/oldroyd_b_channel.hpp"

namespace {

// The FD mean velocity at each of `times` (ascending).
std::vector<double> finite_difference_mean(const mps::OldroydBChannel& c,
                                           const std::vector<double>& times) {
  constexpr int kCells = 200;
  const double dy = 2.0 * c.half_width / kCells;
  const double nu_s = c.solvent_viscosity / c.density;
  const double dt = 0.2 * dy * dy / nu_s;
  std::vector<double> u(kCells, 0.0), tau(kCells + 1, 0.0), rate(kCells + 1, 0.0);
  std::vector<double> out;
  double t = 0.0;
  for (const double until : times) {
    for (; t < until - 0.5 * dt; t += dt) {
      for (int f = 0; f <= kCells; ++f) {
        const double below = f > 0 ? u[f - 1] : -u[0];
        const double above = f < kCells ? u[f] : -u[kCells - 1];
        rate[f] = (above - below) / dy;
      }
      for (int k = 0; k < kCells; ++k) {
        const double stress_jump =
            c.solvent_viscosity * (rate[k + 1] - rate[k]) + tau[k + 1] - tau[k];
        u[k] += dt * (c.body_force + stress_jump / (c.density * dy));
      }
      for (int f = 0; f <= kCells; ++f) {
        tau[f] += dt * (c.polymer_viscosity * rate[f] - tau[f]) / c.lambda;
      }
    }
    double mean = 0.0;
    for (const double v : u) mean += v / kCells;
    out.push_back(mean);
  }
  return out;
}

TEST(OldroydBChannelSeries, AgreesWithAFiniteDifferenceIntegration) {
  const mps::OldroydBChannel channel;
  const std::vector<double> times = {0.05, 0.15, 0.25, 0.4, 0.55, 0.7, 0.9, 1.2, 1.5};
  const std::vector<double> fd = finite_difference_mean(channel, times);
  const double peak = channel.mean_velocity(0.25);
  for (std::size_t k = 0; k < times.size(); ++k) {
    const double series = channel.mean_velocity(times[k]);
    std::printf("t = %.2f s: series %.6f mm/s, finite differences %.6f mm/s\n", times[k],
                1e3 * series, 1e3 * fd[k]);
    EXPECT_NEAR(series, fd[k], 1e-3 * peak) << "t = " << times[k];
  }
}

TEST(OldroydBChannelSeries, StartsWithTheBodyForceAndEndsNewtonian) {
  const mps::OldroydBChannel c;
  const double t = 1e-4;  // u ~ g t in the core; the walls' boundary layers are ~sqrt(nu t) thin
  EXPECT_NEAR(c.mean_velocity(t), c.body_force * t, 0.01 * c.body_force * t);
  EXPECT_NEAR(c.mean_velocity(30.0), c.steady_mean_velocity(), 1e-6 * c.steady_mean_velocity());
  for (const double y : {0.0, 0.004, -0.008}) {
    EXPECT_NEAR(c.velocity(y, 30.0), c.steady_velocity(y), 1e-5 * c.steady_velocity(0.0));
  }
  EXPECT_NEAR(c.steady_mean_velocity(), 6.6667e-3, 1e-7);  // rho g h^2 / (3 mu0)
}

}  // namespace
