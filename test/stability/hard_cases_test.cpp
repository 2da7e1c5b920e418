// Hard cases that must stay numerically stable: no NaN/Inf, bounded velocity, density error and
// energy, no particle lost; and when the stepper has to roll back and halve the time step, it says
// so (a "rollback" event) and recovers -- or, when it cannot, fails with the last good state.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/app/simulation_run.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

std::string scene_file(const std::string& name) {
  return std::string(MPS_SOURCE_DIR) + "/config/scenes/" + name;
}

struct Health {
  bool finite = true;
  double max_speed = 0.0;
  bool inside = true;
};

// Every particle finite and inside the box [lo, hi] (the tank plus a margin for splashes).
Health check(const World& w, const Vec3& lo, const Vec3& hi) {
  Health h;
  const auto& p = w.particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (!p.position[i].allFinite() || !p.velocity[i].allFinite() || !std::isfinite(p.pressure[i])) {
      h.finite = false;
    }
    h.max_speed = std::max(h.max_speed, p.velocity[i].norm());
    for (int a = 0; a < w.dimension(); ++a) {
      if (p.position[i][a] < lo[a] || p.position[i][a] > hi[a]) h.inside = false;
    }
  }
  return h;
}

int count_events(const Stepper& s, const std::string& type) {
  int n = 0;
  for (const auto& e : s.events().all()) n += e.type == type ? 1 : 0;
  return n;
}

// The dam break over a Courant sweep. The Courant number of a step is dt u_max / l0 with u_max
// the fastest particle at the step's start (what the adaptive step sizes dt by); the run records
// it for every accepted step. The tank walls are raised from 0.6 m to 2 m so that splashes stay
// inside: "no particle lost" is then a property of the numerics, not of the tank's height.
// Independent answer: the collapse only converts potential energy into motion and dissipates it
// (viscosity, the inelastic collision model): the mechanical energy E = sum m (u^2 / 2 + g y)
// never exceeds its initial value E0 = 306 J/m. Tolerance: a rise of 0.5 % of E0. In the stable
// range the largest rise measured is 0.04 % (the PPE's compressibility and the first-order time
// integration), and an unstable run gains 6-10 % at the impact on the far wall before it blows
// up, so the bound separates the two by an order of magnitude either way.
struct CourantRun {
  RunSummary summary;
  std::vector<double> courant;   // of each accepted step while u_max > 1 m/s (the collapse)
  double max_energy_rise = 0.0;  // max (E - E0) / E0
  Health health;
  std::size_t particles_before = 0, particles_after = 0;
  int rollback_events = 0;
};

CourantRun dam_break_at(const std::vector<std::string>& overrides) {
  const auto registry = EffectRegistry::builtin();
  std::vector<std::string> o = overrides;
  o.push_back("bodies[1].max=[1.0, 2.0]");
  Scene scene = load_scene(scene_file("dam_break_2d.yaml"), registry, o);
  const World& w = *scene.world;
  const double l0 = w.spacing, mass = 1000.0 * l0 * l0;
  const auto energy = [&] {
    double e = 0.0;
    const auto& p = w.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == ParticleKind::Fluid) {
        e += mass * (0.5 * p.velocity[i].squaredNorm() + 9.81 * p.position[i].y());
      }
    }
    return e;
  };
  CourantRun c;
  c.particles_before = w.particles.size();
  const double e0 = energy();
  RunOptions options;
  options.duration = 1.0;
  SimulationRun run(scene, options);
  double u_start = 0.0;  // u_max at the start of the next step
  c.summary = run.run([&](const StepReport& r) {
    if (u_start > 1.0) c.courant.push_back(r.dt * u_start / l0);
    u_start = r.max_speed;
    c.max_energy_rise = std::max(c.max_energy_rise, energy() / e0 - 1.0);
    return true;
  });
  c.health = check(w, Vec3(-0.11, -0.11, 0), Vec3(1.11, 2.0, 0));
  c.particles_after = w.particles.size();
  c.rollback_events = count_events(*scene.stepper, "rollback");
  std::sort(c.courant.begin(), c.courant.end());
  return c;
}

double median(const std::vector<double>& v) {
  return v.empty() ? std::nan("") : v[v.size() / 2];
}

void expect_sound(const CourantRun& c) {
  ASSERT_TRUE(c.summary.completed) << c.summary.failure;
  EXPECT_TRUE(c.health.finite);
  EXPECT_TRUE(c.health.inside);
  EXPECT_EQ(c.particles_after, c.particles_before);
  EXPECT_LT(c.max_energy_rise, 0.005) << "the mechanical energy rose";
  EXPECT_EQ(c.rollback_events, c.summary.rollbacks) << "every rollback is an event";
}

// Stable range: Courant 0.1 and 0.25 requested, with the stepper's guards out of the way
// (max_courant twice the request, max_speed 100 m/s, 30 times the free-fall speed): the collapse
// runs at the requested number (the median accepted step within 1 % of it) and conserves what it
// must. Measured: medians 0.100 and 0.250, energy rise 0.04 % and below 0.
class DamBreakCourantSweep : public ::testing::TestWithParam<double> {};

TEST_P(DamBreakCourantSweep, RunsAtTheRequestedCourantNumber) {
  const double courant = GetParam();
  const CourantRun c = dam_break_at(
      {"time_step={mode: adaptive, max_dt: 0.005, courant: " + std::to_string(courant) + "}",
       "stability={max_courant: " + std::to_string(2 * courant) + ", max_speed: 100.0}"});
  std::printf(
      "Courant %.2f requested: accepted median %.3f over %zu steps, energy rise %.2g, "
      "rollbacks %d\n",
      courant, median(c.courant), c.courant.size(), c.max_energy_rise, c.summary.rollbacks);
  expect_sound(c);
  ASSERT_GT(c.courant.size(), 50u);
  EXPECT_NEAR(median(c.courant), courant, 0.01 * courant);
}

INSTANTIATE_TEST_SUITE_P(Courant, DamBreakCourantSweep, ::testing::Values(0.1, 0.25));

// Beyond the stable range the request is not what runs. Without the guards the dam break blows up
// (measured: Courant 0.5 at max_dt 2.5 ms and 0.7 at 5 ms gain 6-10 % energy at the impact and
// fail; Courant 1 and 2 fail by t = 0.26 s); with the scene's guards (stability.max_courant 0.5,
// the default, and its max_speed 10 m/s) a step whose end state exceeds Courant 0.5 is rolled back
// and the step grows back slowly, so a request of 0.5, 1 or 2 runs at about 0.33 (median, measured
// by the step's start speed; at most 0.5 by its end speed) and Courant 1 and 2 give the same run.
// What is checked: the run is sound as above, the accepted steps stay within the guard (by the
// start speed, which can exceed the end speed's 0.5 by a deceleration: at most 10 %), and the
// rollbacks that enforce it are reported.
class DamBreakAboveStableCourant : public ::testing::TestWithParam<double> {};

TEST_P(DamBreakAboveStableCourant, IsCappedByMaxCourant) {
  const double courant = GetParam();
  const CourantRun c = dam_break_at(
      {"time_step={mode: adaptive, max_dt: 0.005, courant: " + std::to_string(courant) + "}"});
  std::printf(
      "Courant %.1f requested: accepted median %.3f, largest %.3f over %zu steps, energy "
      "rise %.2g, rollbacks %d\n",
      courant, median(c.courant), c.courant.empty() ? 0.0 : c.courant.back(), c.courant.size(),
      c.max_energy_rise, c.summary.rollbacks);
  expect_sound(c);
  ASSERT_FALSE(c.courant.empty());
  EXPECT_LE(c.courant.back(), 1.1 * 0.5);
  EXPECT_LT(median(c.courant), 0.5);
  EXPECT_GT(c.summary.rollbacks, 0) << "the guard rolled steps back";
}

INSTANTIATE_TEST_SUITE_P(Courant, DamBreakAboveStableCourant, ::testing::Values(0.5, 1.0, 2.0));

// 10^4 steps of water at rest (coarse, l0 = 0.05 m, so it stays quick). Standard MPS lets the
// square lattice rearrange and its pressure is noisy; the motion must stay a small fraction of the
// potential-energy scale rho g H^2 W / 2 = 613 J/m (measured: under 1 %; bound 5 %), the surface
// near H = 0.5 m and every particle in the tank.
TEST(LongHydrostatic, TenThousandStepsStayCalm) {
  const auto registry = EffectRegistry::builtin();
  Scene scene = load_scene(scene_file("hydrostatic_2d.yaml"), registry, {"spacing=0.05"});
  const std::size_t n0 = scene.world->particles.size();
  RunOptions options;
  options.duration = 10.0;  // dt = 1 ms
  SimulationRun run(scene, options);
  double max_ke = 0.0;
  const RunSummary s = run.run([&](const StepReport&) {
    const auto& p = scene.world->particles;
    double ke = 0.0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (moves_freely(p.kind[i])) ke += 0.5 * 1000.0 * 0.05 * 0.05 * p.velocity[i].squaredNorm();
    }
    max_ke = std::max(max_ke, ke);
    return true;
  });
  ASSERT_TRUE(s.completed) << s.failure;
  EXPECT_GE(s.steps, 10000);
  const Health h = check(*scene.world, Vec3(-0.21, -0.21, 0), Vec3(0.71, 0.7, 0));
  EXPECT_TRUE(h.finite);
  EXPECT_TRUE(h.inside);
  EXPECT_EQ(scene.world->particles.size(), n0);
  EXPECT_LT(max_ke, 0.05 * 1000.0 * 9.81 * 0.5 * 0.5 * 0.5 / 2.0);
}

// Two water blocks started overlapping (the second shifted by 0.4 l0 into the first): the collision
// model and the pressure push them apart without an explosion.
TEST(OverlappingStart, PushesApartWithoutExplosion) {
  const char* yaml = R"(
name: overlap
dimension: 2
spacing: 0.025
time_step: {mode: fixed, dt: 0.001}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: a, material: water, shape: box, min: [0.0, 0.0], max: [0.25, 0.25]}
  - {name: b, material: water, shape: box, min: [0.01, 0.0], max: [0.26, 0.25]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0], max: [0.5, 0.5], fill: hollow,
     open: [+y]}
effects:
  - {type: gravity, g: [0.0, -9.81]}
)";
  const auto registry = EffectRegistry::builtin();
  // The loader keeps one particle per lattice site, so shift body b by hand by 0.4 l0.
  Scene scene = load_scene_text(yaml, "overlap.yaml", registry);
  auto& p = scene.world->particles;
  int shifted = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (moves_freely(p.kind[i]) && p.position[i].x() < 0.1 && p.position[i].y() < 0.1) {
      p.position[i].x() += 0.4 * 0.025;  // now 0.6 l0 from its right-hand neighbour
      ++shifted;
    }
  }
  ASSERT_GT(shifted, 0);
  const std::size_t n0 = p.size();
  RunOptions options;
  options.duration = 0.3;
  SimulationRun run(scene, options);
  const RunSummary s = run.run();
  ASSERT_TRUE(s.completed) << s.failure;
  const Health h = check(*scene.world, Vec3(-0.11, -0.11, 0), Vec3(0.61, 1.0, 0));
  EXPECT_TRUE(h.finite);
  EXPECT_TRUE(h.inside);
  EXPECT_LT(h.max_speed, 5.0);
  EXPECT_EQ(scene.world->particles.size(), n0);
}

const char* kFastBlock = R"(
name: fast_block
dimension: 2
spacing: 0.025
time_step: {mode: fixed, dt: 0.004}
stability: {max_courant: 0.5, max_rollbacks: 4}
collision: {enabled: false}
materials:
  water: {behaviour: fluid, density: 1000.0}
bodies:
  - {name: a, material: water, shape: box, min: [0.0, 0.0], max: [0.1, 0.1], velocity: [5.0, 0.0]}
)";

// A block at 5 m/s with dt = 4 ms has Courant 0.8 > max_courant 0.5: the step is rolled back and
// retried with 2 ms (Courant 0.4), which passes; the rollback is an event and the run goes on.
TEST(Rollback, HalvesTheStepSaysSoAndRecovers) {
  const auto registry = EffectRegistry::builtin();
  Scene scene = load_scene_text(kFastBlock, "fast.yaml", registry);
  RunOptions options;
  options.duration = 0.02;
  SimulationRun run(scene, options);
  const RunSummary s = run.run();
  ASSERT_TRUE(s.completed) << s.failure;
  EXPECT_GT(s.rollbacks, 0);
  EXPECT_GT(count_events(*scene.stepper, "rollback"), 0);
  EXPECT_GE(scene.world->time, 0.02 - 1e-12);  // the last step may end past the duration
  EXPECT_LT(scene.world->time, 0.024);
}

// With max_speed below the block's speed no step can pass: after max_rollbacks the stepper gives
// up with a one-line reason, and the world is the last good state (finite, time unchanged).
TEST(Rollback, FailsCleanlyWhenItCannotRecover) {
  const auto registry = EffectRegistry::builtin();
  Scene scene = load_scene_text(kFastBlock, "fast.yaml", registry, {"stability.max_speed=1.0"});
  const Vec3 x0 = scene.world->particles.position[0];
  try {
    scene.stepper->step();
    FAIL() << "expected SimulationFailure";
  } catch (const SimulationFailure& e) {
    EXPECT_NE(std::string(e.what()).find("rollbacks"), std::string::npos);
    EXPECT_EQ(std::string(e.what()).find('\n'), std::string::npos);
  }
  EXPECT_EQ(scene.world->time, 0.0);
  EXPECT_EQ(scene.world->particles.position[0], x0);
  EXPECT_EQ(count_events(*scene.stepper, "rollback"), 5);
}

}  // namespace
}  // namespace mps
