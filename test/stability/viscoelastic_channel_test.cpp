// The log-conformation's hard case: start-up channel flow of an Oldroyd-B fluid at a Weissenberg
// number of 1000 (config/scenes/viscoelastic_channel_2d.yaml: lambda = 100 s, G = 9 mPa, a body
// force along a periodic channel, particle shifting on a jittered lattice), run for 4 s in both
// formulations of the viscoelastic effect.
// Independent answers:
//  - positive definiteness: in a unidirectional flow u_x(y, t) the exact conformation keeps
//    c_yy = 1 and d(det c)/dt = (1 - det c + c_xy^2) / lambda >= 0 while det c <= 1, so det c >= 1
//    and every eigenvalue of c is positive at all times;
//  - the flow itself: the 1D problem rho u_t = rho g + mu_s u_yy + d tau_xy / dy,
//    d tau_xy / dt = G u_y - tau_xy / lambda, d tau_xx / dt = 2 u_y tau_xy - tau_xx / lambda
//    (the upper-convected derivative in simple shear), no slip at y = +-h, integrated here by
//    explicit finite differences on 200 cells (100 or 400 cells give the compared values to four
//    digits).
// What is asserted, with what was measured (one thread):
//  - stress formulation: the shift's Taylor step extrapolates each component of tau on its own,
//    with weights of both signs; that keeps a linear field exact but not the cone of
//    positive-definite tensors, and here c is nearly singular (least eigenvalue ~1 / tr c, c_xx up
//    to 4000). c becomes indefinite from about 1.5 s; measured least eigenvalue -17.7 by 4 s
//    (seven more runs, jitter seeds 1-3 and A = 0.05-0.2: -0.12 to -542 by 4 s, or blew up, one of
//    them). Asserted: the run fails, or some particle's c has an eigenvalue below -0.05.
//  - log conformation: runs the 4 s; c = exp(psi) is positive definite (least eigenvalue
//    measured 0.004); speeds stay below 0.2 m/s (twice the centreline speed without the
//    polymer, g h^2 / (2 nu_s) = 0.1 m/s; measured 0.102, single particles); no particle lost;
//    and against the 1D answer at t = 2 and 4 s:
//     - the centreline speed (the mean u_x over |y| < l0, the two middle rows, against the 1D
//       mean over the same band): the spacing error of the walls' treatment (+0.9 % at 20 rows
//       in validation_viscoelastic_channel; +1.0 / +1.1 % here without shifting), the 1D
//       reference's own (below 1e-3), and what the shifting changes in the flow (measured -1.5
//       to +0.4 % against the same run without it): measured -0.5 % / +1.6 %, tolerance 4 %;
//     - c_xx averaged over the band 0.2 h <= |y| <= 0.8 h (six rows; the 1D faces in the same
//       band): without shifting +0.8 % / +0.5 % (stress formulation +0.7 % / +0.9 %); with it
//       measured -2.5 % / -13 %. The shifted arrangement gives the velocity gradient errors of
//       its own, and at lambda = 100 s the conformation keeps all it ever got (c_xx ~ 1 +
//       strain^2 doubles the strain's error): tolerance 20 %.
//    With walls that carry no polymer stress and the walls' own velocity in the velocity
//    gradient (no mirror), the centreline speed is 3 % / 16 % off.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/effects/viscoelastic/viscoelastic_stress.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

constexpr double kH = 0.01;                 // half-width (m)
constexpr double kG = 0.2;                  // body force (m/s^2)
constexpr double kNuSolvent = 1e-4;         // m^2/s
constexpr double kRho = 1000.0;             // kg/m^3
constexpr double kLambda = 100.0;           // s
constexpr double kModulus = 0.9 / kLambda;  // G = mu0 / lambda (Pa)
constexpr double kEnd = 4.0;                // s
const std::vector<double> kCompareAt = {2.0, 4.0};

// The flow at one time: the mean speed over the middle band |y| < l0 and the mean c_xx over the
// band 0.2 h <= |y| <= 0.8 h.
constexpr double kL0 = 0.001;  // the scene's spacing
struct Sample {
  double centre_speed = 0.0;
  double cxx_band = 0.0;
};
bool in_centre(double y) {
  return std::abs(y) < kL0;
}
bool in_band(double y) {
  return std::abs(y) >= 0.2 * kH && std::abs(y) <= 0.8 * kH;
}

// The 1D answer (see the top of the file) at each of kCompareAt.
std::vector<Sample> reference_1d() {
  constexpr int kCells = 200;
  const double dy = 2.0 * kH / kCells;
  const double dt = 0.2 * dy * dy / kNuSolvent;
  std::vector<double> u(kCells, 0.0), txy(kCells + 1, 0.0), txx(kCells + 1, 0.0);
  std::vector<double> rate(kCells + 1, 0.0), du(kCells, 0.0);
  std::vector<Sample> out;
  double t = 0.0;
  for (const double until : kCompareAt) {
    for (; t < until - 0.5 * dt; t += dt) {
      for (int f = 0; f <= kCells; ++f) {  // faces; u = 0 on the walls (faces 0 and kCells)
        const double below = f > 0 ? u[f - 1] : -u[0];
        const double above = f < kCells ? u[f] : -u[kCells - 1];
        rate[f] = (above - below) / dy;
      }
      for (int c = 0; c < kCells; ++c) {
        du[c] = kG + (kNuSolvent * (rate[c + 1] - rate[c]) + (txy[c + 1] - txy[c]) / kRho) / dy;
      }
      for (int c = 0; c < kCells; ++c) u[c] += dt * du[c];
      for (int f = 0; f <= kCells; ++f) {
        txx[f] += dt * (2.0 * rate[f] * txy[f] - txx[f] / kLambda);
        txy[f] += dt * (kModulus * rate[f] - txy[f] / kLambda);
      }
    }
    Sample s;
    int n_centre = 0, n_band = 0;
    for (int c = 0; c < kCells; ++c) {
      if (in_centre(-kH + (c + 0.5) * dy)) s.centre_speed += u[c], ++n_centre;
    }
    for (int f = 0; f <= kCells; ++f) {
      if (in_band(-kH + f * dy)) s.cxx_band += 1.0 + txx[f] / kModulus, ++n_band;
    }
    s.centre_speed /= n_centre;
    s.cxx_band /= n_band;
    out.push_back(s);
  }
  return out;
}

struct Outcome {
  bool failed = false;
  double failed_at = 0.0;
  double least_eigenvalue = 1.0;  // of c = I + tau / G over the fluid, over the samples
  double max_speed = 0.0;
  bool finite = true;
  std::size_t lost = 0;
  std::vector<Sample> at;  // at kCompareAt
};

// The particles' mean u_x over the middle band and mean c_xx over the band (see Sample).
Sample measure(const mps::World& w) {
  const auto& p = w.particles;
  const auto& tau_xx = p.scalar_field("tau_xx");
  double u = 0.0, cxx = 0.0;
  int n_centre = 0, n_band = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != mps::ParticleKind::Fluid) continue;
    const double y = p.position[i].y();
    if (in_centre(y)) u += p.velocity[i].x(), ++n_centre;
    if (in_band(y)) cxx += 1.0 + tau_xx[i] / kModulus, ++n_band;
  }
  return {n_centre ? u / n_centre : 0.0, n_band ? cxx / n_band : 0.0};
}

double least_eigenvalue(mps::World& w) {
  auto& p = w.particles;
  const auto tau = mps::ViscoelasticStress::fields(p);
  double least = 1.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != mps::ParticleKind::Fluid) continue;
    const mps::Mat3 c = mps::Mat3::Identity() + mps::ViscoelasticStress::tensor(tau, i) / kModulus;
    least = std::min(least, Eigen::SelfAdjointEigenSolver<mps::Mat3>(c).eigenvalues()(0));
  }
  return least;
}

Outcome run(const std::string& formulation) {
  mps::Scene scene =
      mps::load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/viscoelastic_channel_2d.yaml",
                      mps::EffectRegistry::builtin(), {"effects[2].formulation=" + formulation});
  mps::World& w = *scene.world;
  const std::size_t before = w.particles.size();
  Outcome r;
  std::size_t next = 0;
  double next_check = 0.0;
  try {
    while (w.time < kEnd - 1e-9) {
      const double sync = next < kCompareAt.size() ? kCompareAt[next] : kEnd;
      const mps::StepReport report = scene.stepper->step(sync - w.time);
      r.max_speed = std::max(r.max_speed, report.max_speed);
      if (w.time >= next_check) {
        r.least_eigenvalue = std::min(r.least_eigenvalue, least_eigenvalue(w));
        next_check += 0.05;
      }
      if (next < kCompareAt.size() && w.time >= kCompareAt[next] - 1e-9) {
        r.at.push_back(measure(w));
        ++next;
      }
    }
  } catch (const mps::SimulationFailure& e) {
    r.failed = true;
    r.failed_at = w.time;
    std::printf("%s: %s\n", formulation.c_str(), e.what());
  }
  r.least_eigenvalue = std::min(r.least_eigenvalue, least_eigenvalue(w));
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    r.finite =
        r.finite && w.particles.position[i].allFinite() && w.particles.velocity[i].allFinite();
  }
  r.lost = before - w.particles.size();
  std::printf("%s: %s at t = %.3f s, least eigenvalue of c %.4g, max speed %.4f m/s\n",
              formulation.c_str(), r.failed ? "failed" : "ran", w.time, r.least_eigenvalue,
              r.max_speed);
  return r;
}

TEST(ViscoelasticChannel, OnlyTheLogConformationKeepsThePolymerPositiveDefinite) {
  const std::vector<Sample> exact = reference_1d();

  const Outcome log = run("log_conformation");
  EXPECT_FALSE(log.failed) << "failed at t = " << log.failed_at << " s";
  EXPECT_TRUE(log.finite);
  EXPECT_EQ(log.lost, 0u);
  EXPECT_LT(log.max_speed, 0.2);
  EXPECT_GT(log.least_eigenvalue, 0.0) << "exp(psi) must be positive definite";
  ASSERT_EQ(log.at.size(), kCompareAt.size());
  for (std::size_t k = 0; k < kCompareAt.size(); ++k) {
    std::printf("t = %.1f s: centreline %.4f m/s (1D %.4f), band c_xx %.1f (1D %.1f)\n",
                kCompareAt[k], log.at[k].centre_speed, exact[k].centre_speed, log.at[k].cxx_band,
                exact[k].cxx_band);
    EXPECT_NEAR(log.at[k].centre_speed, exact[k].centre_speed, 0.04 * exact[k].centre_speed);
    EXPECT_NEAR(log.at[k].cxx_band, exact[k].cxx_band, 0.2 * exact[k].cxx_band);
  }

  const Outcome stress = run("stress");
  EXPECT_TRUE(stress.failed || stress.least_eigenvalue < -0.05)
      << "the stress formulation kept c positive definite (least eigenvalue "
      << stress.least_eigenvalue << "): the hard case no longer shows the difference";
}

}  // namespace
