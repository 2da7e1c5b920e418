#pragma once
// The decaying shear wave of an Oldroyd-B fluid in a periodic box
// (config/scenes/viscoelastic_shear_wave_2d.yaml), an exact reference for the viscoelastic
// effect used by validation_viscoelastic_shear_wave and by mps_accuracy. With
// u_x = A(t) sin(k y), k = 2 pi / L, the upper-convected terms vanish from tau_xy's equation
// (tau_yy stays 0), so the flow is linear:
//     dA/dt = -(k / rho) B - nu_s k^2 A,     lambda dB/dt + B = mu0 k A,
// with tau_xy = B(t) cos(k y). The parameters are those of the scene file.
#include <cmath>

#include "mps_sim/core/world.hpp"

namespace mps {

struct OldroydBShearWave {
  double length = 0.1;  // L (m), the box
  double density = 1000.0;
  double solvent_nu = 1.0e-4;  // m^2/s
  double lambda = 0.5;         // s
  double mu0 = 1.0;            // Pa s
  double amplitude0 = 0.01;    // A(0) (m/s)

  double wavenumber() const { return 2.0 * M_PI / length; }

  // u_x = A0 sin(k y) on every fluid particle.
  void start(World& w) const {
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      w.particles.velocity[i] =
          Vec3(amplitude0 * std::sin(wavenumber() * w.particles.position[i].y()), 0.0, 0.0);
    }
  }

  // A of the particles: the projection of u_x on sin(k y).
  double amplitude(const World& w) const {
    double s = 0.0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      s += w.particles.velocity[i].x() * std::sin(wavenumber() * w.particles.position[i].y());
    }
    return 2.0 * s / static_cast<double>(w.particles.size());
  }

  // A(t) of the exact ODE, by RK4 with 10^4 steps per second (truncation error ~1e-12 A0).
  double exact_amplitude(double t_end) const {
    const double k = wavenumber();
    const auto f = [&](double a, double b, double& da, double& db) {
      da = -(k / density) * b - solvent_nu * k * k * a;
      db = (mu0 * k * a - b) / lambda;
    };
    const int n = std::max(1, static_cast<int>(1e4 * t_end));
    const double h = t_end / n;
    double a = amplitude0, b = 0.0;
    for (int s = 0; s < n; ++s) {
      double a1, b1, a2, b2, a3, b3, a4, b4;
      f(a, b, a1, b1);
      f(a + 0.5 * h * a1, b + 0.5 * h * b1, a2, b2);
      f(a + 0.5 * h * a2, b + 0.5 * h * b2, a3, b3);
      f(a + h * a3, b + h * b3, a4, b4);
      a += h / 6.0 * (a1 + 2 * a2 + 2 * a3 + a4);
      b += h / 6.0 * (b1 + 2 * b2 + 2 * b3 + b4);
    }
    return a;
  }
};

}  // namespace mps
