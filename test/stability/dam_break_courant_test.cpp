// Hard case: the 2D dam break (config/scenes/dam_break_2d.yaml, l0 = 0.025 m, column 0.25 x 0.5 m
// in a 1.0 m long tank with 0.6 m walls) at large time steps, through the impact on the far wall
// (t ~ 0.35 s), the run-up and the plunge back, to t = 1 s. Each variant must give:
//  - no NaN/Inf, no SimulationFailure; every rollback reported as an event;
//  - speed < 3 sqrt(2 g H) = 9.4 m/s, H = 0.5 m: sqrt(2 g H) = 3.13 m/s is the free-fall speed
//    from the top of the column, the fastest a parcel gets from the column's potential energy;
//    the thin run-up jet on the far wall is squeezed faster (measured up to 7.5 m/s = 2.4 x, see
//    below); an explosion goes to 10^2-10^3 m/s. (The scene's stability.max_speed is 10 m/s.)
//  - max |n* - n0| / n0 < 0.5 over interior fluid (measured 0.17-0.47); 0.5 would be a local
//    collapse of the lattice spacing by ~30 %;
//  - no particle lost: the count stays; no fluid goes through a wall (below the wall top, every
//    fluid particle stays within the first wall layers, x in [-l0/2, 1 + l0/2], y >= -l0/2). The
//    run-up reaches ~1.2 m, twice the wall, so a few particles may go over the top: that is
//    physics, they are counted (at most 5 % of the water; measured 0-1 of 200) and must stay
//    within 0.5 m of the tank.
// The run is stopped at the first step that violates a bound (so an exploding run cannot grow
// the neighbour grid without limit), and the failure names the step, time and bound.
//
// Measured on this engine (2D, 1 thread; max speed / max density error / rollbacks):
//   fixed dt = 1 ms (Courant ~0.2, the scene's own):  4.88 m/s / 0.17 / 0
//   fixed dt = 2 ms:                                  5.89 m/s / 0.47 / 1
//   fixed dt = 4 ms:                                  4.24 m/s / 0.32 / 13
//   adaptive, courant 0.5 (max_dt 10 ms):             6.27 m/s / 0.39 / 24
//   adaptive, courant 1.0 (max_dt 10 ms):             7.54 m/s / 0.46 / 56
// History: before stability.max_courant defaulted to 0.5 and the scene set max_speed 10 m/s,
// the last three variants failed (fixed 4 ms: particles thrown through the walls; courant 0.5:
// SimulationFailure at the wall impact, t = 0.348 s; courant 1.0: a rollback accepted a retry at
// dt = 1.2e-5 s with 949 m/s and the state exploded). The mechanism is still there for scenes
// without a physical max_speed: a rollback halves dt, but a velocity that comes from the
// pressure correction of an existing density error grows like 1/dt (the PPE source is
// (n* - n0) / dt^2), so max|u| dt / l0 does not drop and the retry at a small dt is accepted with
// a huge speed (see overlap_test.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "mps_sim/app/simulation_run.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

constexpr double kG = 9.81;
constexpr double kColumnHeight = 0.5;
constexpr double kTankLength = 1.0;
constexpr double kWallTop = 0.6;
constexpr double kSpillMargin = 0.5;  // m

struct Bounds {
  double x_lo, x_hi;  // the inner faces' first wall layers: no fluid below the wall top beyond
  double wall_top;    // top of the side walls (0.6 m); above it water may spill over
  double y_lo, y_hi;  // floor (first wall layer) and the height the speed bound allows
  double margin;      // how far outside the tank a spilled particle may be
  double speed, density_error;
};

// Checks the state after a step; returns the first violation ("" if none). Fluid that goes over
// the top of a side wall is physics, not a numerical loss (the run-up on the far wall rises to
// ~1.2 m, twice the wall): such particles are remembered in `spilled`, must stay within the tank's
// bounding box plus a margin, and are exempt from the through-the-wall check afterwards.
std::string violation(const World& w, const StepReport& r, const Bounds& b,
                      std::set<std::int64_t>& spilled) {
  std::ostringstream why;
  const auto& p = w.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const Vec3& x = p.position[i];
    const Vec3& u = p.velocity[i];
    if (!x.allFinite() || !u.allFinite() || !std::isfinite(p.pressure[i])) {
      why << "particle " << p.id[i] << " is not finite";
      return why.str();
    }
    if (p.kind[i] != ParticleKind::Fluid) continue;
    const bool outside_walls = x.x() < b.x_lo || x.x() > b.x_hi;
    if (outside_walls && x.y() > b.wall_top) spilled.insert(p.id[i]);
    if ((outside_walls && !spilled.count(p.id[i])) || x.y() < b.y_lo) {
      why << "fluid particle " << p.id[i] << " went through a wall: (" << x.x() << ", " << x.y()
          << ")";
      return why.str();
    }
    if (x.x() < b.x_lo - b.margin || x.x() > b.x_hi + b.margin || x.y() > b.y_hi) {
      why << "fluid particle " << p.id[i] << " left the tank: (" << x.x() << ", " << x.y() << ")";
      return why.str();
    }
    if (u.norm() > b.speed) {
      why << "fluid particle " << p.id[i] << " at " << u.norm() << " m/s > " << b.speed;
      return why.str();
    }
  }
  if (r.max_density_error > b.density_error) {
    why << "density error " << r.max_density_error << " > " << b.density_error;
    return why.str();
  }
  return "";
}

struct Variant {
  const char* name;
  std::vector<std::string> overrides;
};

std::ostream& operator<<(std::ostream& os, const Variant& v) {
  return os << v.name;
}

class DamBreakLargeStep : public ::testing::TestWithParam<Variant> {};

TEST_P(DamBreakLargeStep, StaysBoundedThroughTheImpact) {
  const Variant& v = GetParam();
  const auto registry = EffectRegistry::builtin();
  Scene scene = load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/dam_break_2d.yaml",
                           registry, v.overrides);
  const World& w = *scene.world;
  const double l0 = w.spacing;
  const std::size_t n0 = w.particles.size();
  const std::size_t fluid0 = w.count(ParticleKind::Fluid);
  const double v_free_fall = std::sqrt(2.0 * kG * kColumnHeight);
  const double speed_bound = 3.0 * v_free_fall;
  const Bounds b{-0.5 * l0,
                 kTankLength + 0.5 * l0,
                 kWallTop,
                 -0.5 * l0,
                 kColumnHeight + speed_bound * speed_bound / (2.0 * kG),
                 kSpillMargin,
                 speed_bound,
                 0.5};
  std::set<std::int64_t> spilled;

  RunOptions options;
  options.duration = 1.0;
  SimulationRun run(scene, options);
  std::string bad;
  double max_speed = 0.0, max_density_error = 0.0;
  const RunSummary s = run.run([&](const StepReport& r) {
    max_speed = std::max(max_speed, r.max_speed);
    max_density_error = std::max(max_density_error, r.max_density_error);
    bad = violation(w, r, b, spilled);
    if (!bad.empty()) {
      bad = "step " + std::to_string(w.step) + ", t = " + std::to_string(w.time) + " s: " + bad;
      return false;
    }
    return true;
  });
  std::cout << "[dam break " << v.name << "] steps " << s.steps << ", t = " << w.time
            << " s, rollbacks " << s.rollbacks << ", max speed " << max_speed
            << " m/s, max density error " << max_density_error << ", spilled over the walls "
            << spilled.size() << "\n";

  EXPECT_TRUE(s.failure.empty()) << s.failure;
  EXPECT_TRUE(bad.empty()) << bad;
  EXPECT_TRUE(s.completed && w.time >= 1.0 - 1e-9) << "stopped at t = " << w.time;
  // No particle vanishes silently: those that fell out of the domain after spilling over the
  // 0.6 m wall were removed by the stepper and counted (particles_left_domain events).
  EXPECT_EQ(w.particles.size() + s.particles_left, n0);
  EXPECT_EQ(w.count(ParticleKind::Fluid) + s.particles_left, fluid0);
  EXPECT_LE(s.particles_left, spilled.size());
  EXPECT_LE(spilled.size(), fluid0 / 20) << "more than 5 % of the water went over the walls";
  // Every rollback is reported as an event.
  int rollback_events = 0;
  for (const auto& e : scene.stepper->events().all()) rollback_events += e.type == "rollback";
  EXPECT_EQ(rollback_events, s.rollbacks);
}

INSTANTIATE_TEST_SUITE_P(
    TimeSteps, DamBreakLargeStep,
    ::testing::Values(
        Variant{"fixed_dt_1ms", {"time_step={mode: fixed, dt: 0.001}"}},
        Variant{"fixed_dt_2ms", {"time_step={mode: fixed, dt: 0.002}"}},
        Variant{"fixed_dt_4ms", {"time_step={mode: fixed, dt: 0.004}"}},
        Variant{"courant_0_5", {"time_step={mode: adaptive, max_dt: 0.01, courant: 0.5}"}},
        Variant{"courant_1_0", {"time_step={mode: adaptive, max_dt: 0.01, courant: 1.0}"}}),
    [](const ::testing::TestParamInfo<Variant>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace mps
