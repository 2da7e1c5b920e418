#pragma once
// Start-up plane Poiseuille flow of an Oldroyd-B fluid: the exact series solution of Waters &
// King (N. D. Waters and M. J. King, "Unsteady flow of an elastico-viscous liquid", Rheologica
// Acta 9, 345-355, 1970) in its plane-channel form, an exact reference for the viscoelastic effect
// beside walls (validation_viscoelastic_channel, mps_accuracy). A fluid of density rho between
// walls at y = -h and y = +h, at rest until t = 0, is driven along x by a body force g from t = 0:
//     rho u_t = rho g + mu_s u_yy + d tau / dy,    tau + lambda tau_t = mu_p u_y,
// u(+-h, t) = 0, u = tau = 0 at t = 0 (tau = tau_xy; the upper-convected terms drop out of the
// shear stress's equation in a unidirectional flow, and tau_xx = N1 follows separately).
// Steady state: the Newtonian profile of mu0 = mu_s + mu_p, u = rho g (h^2 - y^2) / (2 mu0),
// mean rho g h^2 / (3 mu0), wall shear rate rho g h / mu0, and N1 = 2 lambda mu_p (du/dy)^2.
// Start-up: with u = sum_n B_n(t) cos(k_n y), k_n = (2n + 1) pi / (2h), each mode obeys
//     rho lambda B'' + (rho + mu_s lambda k^2) B' + mu0 k^2 B = rho g f_n,
// f_n = 4 (-1)^n / ((2n + 1) pi) the cosine coefficients of 1 on (-h, h); (1 + lambda d/dt)
// applied to the momentum equation eliminates tau. The initial conditions come from the
// first-order system itself: B_n(0) = 0 and, since tau(0) = 0, B_n'(0) = g f_n (the fluid starts
// with the acceleration g). With the steady coefficient
// b_n = rho g f_n / (mu0 k_n^2) and D = B - b, D'' + 2 a D' + w0^2 D = 0 is a damped
// oscillator: a = (rho + mu_s lambda k^2) / (2 rho lambda), w0^2 = mu0 k^2 / (rho lambda).
// In the variables of Waters & King (y in units of the width 2h, the elasticity number
// E = lambda mu0 / (rho (2h)^2), beta = mu_s / mu0) this is their series, with
// alpha_N = 1 + beta E N^2 and gamma_N = 1 + beta E N^2 - 2 E N^2, N = (2n + 1) pi.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/core/world.hpp"

namespace mps {

struct OldroydBChannel {
  double half_width = 0.01;        // h (m)
  double density = 1000.0;         // rho (kg/m^3)
  double body_force = 0.2;         // g (m/s^2)
  double solvent_viscosity = 0.1;  // mu_s (Pa s)
  double polymer_viscosity = 0.9;  // mu_p (Pa s)
  double lambda = 0.5;             // relaxation time (s)
  int modes = 4000;                // terms of the series (the mean's n-th term falls like n^-4)

  double total_viscosity() const { return solvent_viscosity + polymer_viscosity; }
  double steady_velocity(double y) const {
    return density * body_force * (half_width * half_width - y * y) / (2.0 * total_viscosity());
  }
  double steady_mean_velocity() const {
    return density * body_force * half_width * half_width / (3.0 * total_viscosity());
  }
  double wall_shear_rate() const { return density * body_force * half_width / total_viscosity(); }
  // N1 = tau_xx - tau_yy = 2 lambda mu_p gamma^2 at shear rate gamma (steady simple shear).
  double first_normal_stress_difference(double shear_rate) const {
    return 2.0 * lambda * polymer_viscosity * shear_rate * shear_rate;
  }

  // --set overrides of config/scenes/viscoelastic_channel_2d.yaml that make it this problem at
  // particle spacing l0: every physical parameter set from here (UCM polymer), on a clean
  // lattice (no particle shifting, no jitter: the comparison is of the operators beside the
  // walls, with the rows sliding past each other as the flow shears them). The periodic length
  // is 12 mm, or 12 l0 where that is longer (the neighbour search needs three cells of
  // re + skin across), and the domain holds the four wall layers beyond each wall.
  std::vector<std::string> scene_overrides(double l0) const {
    const auto num = [](double v) {
      char b[32];
      std::snprintf(b, sizeof b, "%.12g", v);
      return std::string(b);
    };
    const double length = std::max(0.012, 12.0 * l0);
    const double reach = half_width + 6.0 * l0;
    return {"spacing=" + num(l0),
            "domain.min=[0.0, " + num(-reach) + "]",
            "domain.max=[" + num(length) + ", " + num(reach) + "]",
            "bodies[0].min=[0.0, " + num(-half_width) + "]",
            "bodies[0].max=[" + num(length) + ", " + num(half_width) + "]",
            "bodies[0].jitter=0",
            "bodies[1].min=[0.0, " + num(-half_width) + "]",
            "bodies[1].max=[" + num(length) + ", " + num(half_width) + "]",
            "shifting.method=none",
            "materials.fluid.density=" + num(density),
            "materials.fluid.viscosity=" + num(solvent_viscosity / density),
            "effects[0].g=[" + num(body_force) + ", 0.0]",
            "effects[2].model=ucm",
            "effects[2].relaxation_time=" + num(lambda),
            "effects[2].polymer_viscosity=" + num(polymer_viscosity)};
  }

  // u(y, t) by the series.
  double velocity(double y, double t) const {
    double u = 0.0;
    for (int n = 0; n < modes; ++n) u += mode(n, t) * std::cos(wavenumber(n) * y);
    return u;
  }
  // The mean over the width, (1 / 2h) int u dy = sum_n B_n(t) sin(k_n h) / (k_n h).
  double mean_velocity(double t) const {
    double u = 0.0;
    for (int n = 0; n < modes; ++n) {
      u += mode(n, t) * std::sin(wavenumber(n) * half_width) / (wavenumber(n) * half_width);
    }
    return u;
  }

  // The particles' mean u_x over the fluid: on the lattice, the midpoint rule of the mean over
  // the width (its own error ~ (l0 / h)^2 / 8 relative).
  static double mean_fluid_velocity(const World& w) {
    double sum = 0.0;
    long n = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      if (w.particles.kind[i] != ParticleKind::Fluid) continue;
      sum += w.particles.velocity[i].x();
      ++n;
    }
    return n > 0 ? sum / static_cast<double>(n) : 0.0;
  }

 private:
  double wavenumber(int n) const { return (2 * n + 1) * M_PI / (2.0 * half_width); }

  // B_n(t) = b_n + D(t), D(0) = -b_n, D'(0) = g f_n.
  double mode(int n, double t) const {
    const double k = wavenumber(n);
    const double f = 4.0 * ((n % 2) ? -1.0 : 1.0) / ((2 * n + 1) * M_PI);
    const double b = density * body_force * f / (total_viscosity() * k * k);
    if (t <= 0.0) return 0.0;
    const double a = (density + solvent_viscosity * lambda * k * k) / (2.0 * density * lambda);
    const double w0_squared = total_viscosity() * k * k / (density * lambda);
    const double d0 = -b, d1 = body_force * f;
    // The roots s = -a +- sqrt(a^2 - w0^2) of the characteristic polynomial, complex where the
    // mode oscillates; the slow root of an overdamped mode as w0^2 / s_fast (no cancellation).
    const std::complex<double> root = std::sqrt(std::complex<double>(a * a - w0_squared, 0.0));
    const std::complex<double> fast = -a - root;
    const std::complex<double> slow = w0_squared / fast;
    const std::complex<double> gap = slow - fast;
    if (std::abs(gap) < 1e-9 * a) {  // critically damped: D = (d0 + (d1 + a d0) t) e^(-a t)
      return b + (d0 + (d1 + a * d0) * t) * std::exp(-a * t);
    }
    const std::complex<double> c_slow = (d1 - fast * d0) / gap;
    const std::complex<double> c_fast = d0 - c_slow;
    return b + std::real(c_slow * std::exp(slow * t) + c_fast * std::exp(fast * t));
  }
};

}  // namespace mps
