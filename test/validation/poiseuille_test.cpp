// Plane Poiseuille flow, 2D: water between two fixed walls at y = -h and y = +h, periodic in x,
// started from rest and driven by a body force g along x, with the full stepper (explicit
// viscosity, pressure Poisson equation, collision). Independent answers:
//  - steady state: U(y) = g (h^2 - y^2) / (2 nu), u_max = g h^2 / (2 nu);
//  - start-up (t > 0): the Fourier series of the diffusion problem with u(y, 0) = 0, u(+-h, t) = 0:
//      u(y, t) = U(y) - sum_n 16 g h^2 (-1)^n / (nu pi^3 (2n+1)^3) cos(k_n y) exp(-nu k_n^2 t),
//      k_n = (2n+1) pi / (2h); the slowest mode decays with tau_0 = 4 h^2 / (pi^2 nu) = 0.041 s.
// Setup: h = 0.01 m, l0 = h/10 (20 particle rows), nu = 1e-3 m^2/s, g = 0.4 m/s^2 so that
// u_max = 0.02 m/s (Re = u_max h / nu = 0.2); the periodic length is 12 l0 (>= 3 search radii of
// (3.1 + 0.3) l0). Adaptive time step: the viscous limit 0.5 lambda / (2 d nu) = 3.1e-4 s binds.
//
// Two wall treatments of the viscosity effect (key `no_slip`) are checked; what was measured, and
// why MPS has that error:
//  - The viscous operator itself is right: the MPS Laplacian is exact for quadratics on a full
//    lattice, and a least-squares fit u = A - c y^2 of the steady profile gives c = 1.002 g/(2 nu)
//    with mirror and 0.997 g/(2 nu) with wall_velocity (tolerance 1.5 %).
//  - no_slip: mirror (the default; wall neighbours take the velocity mirrored through the wall
//    surface, Morris et al. 1997): largest error 0.45 % of u_max at t = 0.02 s and 1.16 % at
//    t = 0.3 s for l0 = h/10 (3.1 % at h/5, 0.45 % at h/20 and t = 0.5 s): the no-slip plane sits
//    within 0.03 l0 of y = +-h. Tolerances 1.5 % and 3 %.
//  - no_slip: wall_velocity (wall and dummy particles simply carry the wall velocity 0, as in
//    Koshizuka's sample code): the no-slip condition then acts outside the fluid's edge, a slip
//    velocity ~ u_max * 2 delta / h, first order in l0: the largest error against the walls at
//    +-h is 6.2 % of u_max at t = 0.02 s and 14.6 % at t = 0.3 s (30.4 % at h/5). Tolerances 9 %
//    and 17 % (= 2 * 0.85 l0 / h). The test finds where the no-slip plane sits: it fits the
//    effective half-width h + delta to the steady profile alone (least squares with the known
//    curvature g / (2 nu)) and then predicts the start-up at t = 0.02 s with the series at that
//    width: a prediction of the dynamics (nu, the start-up time scale), not a fit. Tolerance 1.5 %
//    (measured 0.33 %). The plane must lie beyond the first wall layer (h + l0/2: the zero velocity
//    starts there, and the layers further out only pull it outward) and before the second
//    (h + 1.5 l0), and as an offset in l0 it is the same at h/5 and h/10 within 10 % (a first-order
//    wall error scales with l0). Measured: delta = 0.682 l0 (h/10) and 0.683 l0 (h/5).
//  - Convergence: the steady error at l0 = h/5 over the error at h/10 is 2.08 for wall_velocity
//    (first order; tolerance 1.6 - 2.6) and 2.64 for mirror (at least first order; > 1.6).
//  - The lattice stays aligned: |v_y| is 0 to round-off (bound 1e-3 u_max).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kH = 0.01;                           // half-width, m
constexpr double kNu = 1e-3;                          // m^2/s
constexpr double kUmax = 0.02;                        // m/s
constexpr double kG = kUmax * 2.0 * kNu / (kH * kH);  // 0.4 m/s^2

// Start-up Poiseuille flow between walls at +-half_width.
double analytic(double y, double t, double half_width) {
  const double hw = half_width;
  double u = kG * (hw * hw - y * y) / (2.0 * kNu);
  if (t <= 0.0) return 0.0;
  for (int n = 0; n < 400; ++n) {
    const double m = 2.0 * n + 1.0;
    const double k = m * kPi / (2.0 * hw);
    const double a = 16.0 * kG * hw * hw / (kNu * kPi * kPi * kPi * m * m * m);
    const double decay = std::exp(-kNu * k * k * t);
    if (decay < 1e-300) break;
    u -= (n % 2 ? -a : a) * std::cos(k * y) * decay;
  }
  return u;
}

std::string channel_scene(int rows_per_half_width, const std::string& no_slip) {
  const double l0 = kH / rows_per_half_width;
  const double length = 12 * l0;
  std::ostringstream y;
  y.precision(17);
  y << "name: poiseuille_2d\n"
    << "dimension: 2\n"
    << "spacing: " << l0 << "\n"
    << "domain: {min: [0.0, " << -kH - 6 * l0 << "], max: [" << length << ", " << kH + 6 * l0
    << "], periodic: [x]}\n"
    << "time_step: {mode: adaptive, max_dt: 1.0e-3}\n"
    << "pressure: {solver: cg, preconditioner: incomplete_cholesky, tolerance: 1.0e-8}\n"
    << "materials:\n"
    << "  fluid: {behaviour: fluid, density: 1000.0, viscosity: " << kNu << "}\n"
    << "  plate: {behaviour: fixed_wall}\n"
    << "bodies:\n"
    << "  - {name: fluid, material: fluid, shape: box, min: [0.0, " << -kH << "], max: [" << length
    << ", " << kH
    << "]}\n"
    // A fixed_wall box puts its wall and dummy layers outside the box; open in x, it is two plates.
    << "  - {name: plates, material: plate, shape: box, min: [0.0, " << -kH << "], max: [" << length
    << ", " << kH << "], open: [-x, +x]}\n"
    << "effects:\n"
    << "  - {type: gravity, g: [" << kG << ", 0.0]}\n"
    << "  - {type: viscosity, no_slip: " << no_slip << "}\n";
  return y.str();
}

struct Profile {
  double time = 0.0;
  std::vector<double> y, u;  // per particle row: mean height, mean u_x
  double max_abs_vy = 0.0;
};

Profile measure(const World& w) {
  Profile prof;
  prof.time = w.time;
  std::map<long, std::vector<double>> rows;  // row -> {sum y, sum u, count}
  const auto& p = w.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::Fluid) continue;
    const long r = std::lround(std::floor(p.position[i].y() / w.spacing));
    auto& acc = rows[r];
    acc.resize(3, 0.0);
    acc[0] += p.position[i].y();
    acc[1] += p.velocity[i].x();
    acc[2] += 1.0;
    prof.max_abs_vy = std::max(prof.max_abs_vy, std::abs(p.velocity[i].y()));
  }
  for (const auto& [r, acc] : rows) {
    prof.y.push_back(acc[0] / acc[2]);
    prof.u.push_back(acc[1] / acc[2]);
  }
  return prof;
}

// Largest |u - u_analytic| over the rows, in units of u_max.
double max_error(const Profile& prof, double half_width) {
  double e = 0.0;
  for (std::size_t k = 0; k < prof.y.size(); ++k) {
    e = std::max(e, std::abs(prof.u[k] - analytic(prof.y[k], prof.time, half_width)));
  }
  return e / kUmax;
}

// The half-width H of the steady parabola u = g (H^2 - y^2) / (2 nu) that fits the rows best
// (least squares in H^2, the curvature g / (2 nu) known).
double fitted_half_width(const Profile& prof) {
  double sum = 0.0;
  for (std::size_t k = 0; k < prof.y.size(); ++k) {
    sum += prof.y[k] * prof.y[k] + 2.0 * kNu * prof.u[k] / kG;
  }
  return std::sqrt(sum / prof.y.size());
}

// Least-squares fit u = A - c y^2; returns c / (g / (2 nu)).
double curvature_ratio(const Profile& prof) {
  double s0 = 0, s1 = 0, s2 = 0, t0 = 0, t1 = 0;
  for (std::size_t k = 0; k < prof.y.size(); ++k) {
    const double q = prof.y[k] * prof.y[k];
    s0 += 1;
    s1 += q;
    s2 += q * q;
    t0 += prof.u[k];
    t1 += prof.u[k] * q;
  }
  const double c = -(s0 * t1 - s1 * t0) / (s0 * s2 - s1 * s1);
  return c / (kG / (2.0 * kNu));
}

struct ChannelRun {
  Profile transient, steady;
};

constexpr double kTransientTime = 0.02;  // ~ tau_0 / 2: the profile is half developed
constexpr double kSteadyTime = 0.3;      // ~ 7 tau_0: the start-up terms are below 1e-3

ChannelRun run_channel(int rows_per_half_width, const std::string& no_slip) {
  const auto registry = EffectRegistry::builtin();
  Scene scene =
      load_scene_text(channel_scene(rows_per_half_width, no_slip), "poiseuille_2d", registry);
  World& w = *scene.world;
  EXPECT_EQ(w.count(ParticleKind::Fluid), static_cast<std::size_t>(12 * 2 * rows_per_half_width));
  ChannelRun r;
  bool have_transient = false;
  while (w.time < kSteadyTime - 1e-12) {
    scene.stepper->step();
    if (!have_transient && w.time >= kTransientTime - 1e-12) {
      r.transient = measure(w);
      have_transient = true;
    }
  }
  r.steady = measure(w);
  return r;
}

// The runs at l0 = h / rows (rows 10: the standard one; 5: the coarse one), shared by the tests.
const ChannelRun& shared_run(const std::string& no_slip, int rows = 10) {
  static std::map<std::pair<std::string, int>, ChannelRun> runs;
  auto it = runs.find({no_slip, rows});
  if (it == runs.end())
    it = runs.emplace(std::make_pair(no_slip, rows), run_channel(rows, no_slip)).first;
  return it->second;
}

void expect_one_dimensional(const ChannelRun& r) {
  // Symmetric about the centre line, no cross-flow.
  for (std::size_t k = 0; k < r.steady.u.size() / 2; ++k) {
    EXPECT_NEAR(r.steady.u[k], r.steady.u[r.steady.u.size() - 1 - k], 1e-6 * kUmax);
  }
  EXPECT_LT(r.steady.max_abs_vy, 1e-3 * kUmax);
  EXPECT_LT(r.transient.max_abs_vy, 1e-3 * kUmax);
}

TEST(Poiseuille2D, MirroredNoSlipMatchesStartUpSeriesAndParabola) {
  const ChannelRun& r = shared_run("mirror");
  ASSERT_EQ(r.steady.y.size(), 20u);
  const double e_transient = max_error(r.transient, kH);
  const double e_steady = max_error(r.steady, kH);
  const double curvature = curvature_ratio(r.steady);
  std::cout << "[poiseuille mirror] l0 = h/10: max error / u_max at t = " << r.transient.time
            << " s: " << 100 * e_transient << " %, steady (t = " << r.steady.time
            << " s): " << 100 * e_steady << " %; curvature ratio " << curvature << "\n";
  EXPECT_LT(e_transient, 0.015);
  EXPECT_LT(e_steady, 0.03);
  EXPECT_NEAR(curvature, 1.0, 0.015);
  expect_one_dimensional(r);
}

TEST(Poiseuille2D, WallVelocityNoSlipActsBeyondTheFirstWallLayer) {
  const double l0 = kH / 10;
  const ChannelRun& r = shared_run("wall_velocity");
  ASSERT_EQ(r.steady.y.size(), 20u);
  const double e_transient = max_error(r.transient, kH);
  const double e_steady = max_error(r.steady, kH);
  // Where the no-slip plane sits, from the steady profile alone; then the start-up predicted.
  const double width = fitted_half_width(r.steady);
  const double offset = (width - kH) / l0;
  const double e_transient_eff = max_error(r.transient, width);
  const double e_steady_eff = max_error(r.steady, width);
  const ChannelRun& coarse = shared_run("wall_velocity", 5);
  ASSERT_EQ(coarse.steady.y.size(), 10u);
  const double offset_coarse = (fitted_half_width(coarse.steady) - kH) / (kH / 5);
  const double curvature = curvature_ratio(r.steady);
  std::cout << "[poiseuille wall_velocity] l0 = h/10: max error / u_max at t = " << r.transient.time
            << " s: " << 100 * e_transient << " %, steady (t = " << r.steady.time
            << " s): " << 100 * e_steady << " %; no-slip plane fitted to the steady profile at h + "
            << offset << " l0 (h/5: " << offset_coarse
            << " l0); the start-up predicted with it: " << 100 * e_transient_eff << " % (steady "
            << 100 * e_steady_eff << " %); curvature ratio " << curvature << "\n";
  EXPECT_LT(e_transient, 0.09);
  EXPECT_LT(e_steady, 0.17);
  EXPECT_GT(offset, 0.5) << "inside the first wall layer";
  EXPECT_LT(offset, 1.5) << "beyond the second wall layer";
  EXPECT_NEAR(offset_coarse / offset, 1.0, 0.10) << "the offset scales with l0";
  EXPECT_LT(e_transient_eff, 0.015) << "the start-up with the fitted wall";
  EXPECT_NEAR(curvature, 1.0, 0.015);
  expect_one_dimensional(r);
}

TEST(Poiseuille2D, WallErrorShrinksWithSpacing) {
  for (const std::string no_slip : {"mirror", "wall_velocity"}) {
    const double coarse = max_error(shared_run(no_slip, 5).steady, kH);
    const double fine = max_error(shared_run(no_slip).steady, kH);
    std::cout << "[poiseuille " << no_slip
              << "] steady max error / u_max: l0 = h/5: " << 100 * coarse
              << " %, l0 = h/10: " << 100 * fine << " %, ratio " << coarse / fine << "\n";
    EXPECT_GT(coarse / fine, 1.6) << no_slip;
    if (no_slip == "wall_velocity") {
      EXPECT_LT(coarse / fine, 2.6) << "first order";
    }
  }
}

}  // namespace
}  // namespace mps
