// Hard cases that must stay numerically stable: no NaN/Inf, bounded velocity, density error and
// energy, no particle lost; and when the stepper has to roll back and halve the time step, it says
// so (a "rollback" event) and recovers -- or, when it cannot, fails with the last good state.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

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

// Dam break with the adaptive step at Courant numbers 0.5, 1 and 2 (the usual choice is 0.1-0.2).
// Free fall from the column's 0.5 m gives sqrt(2 g H) = 3.1 m/s; the scene's max_speed (10 m/s,
// about three times that) rolls back any step that exceeds it. The tank walls are raised from
// 0.6 m to 2 m so that splashes, which MPS throws over a 0.6 m wall at Courant 0.5, stay inside:
// "no particle lost" is then a property of the numerics, not of the tank's height. Walls are
// 4 l0 = 0.1 m thick.
class DamBreakCourant : public ::testing::TestWithParam<double> {};

TEST_P(DamBreakCourant, StaysBounded) {
  const auto registry = EffectRegistry::builtin();
  const double courant = GetParam();
  Scene scene = load_scene(
      scene_file("dam_break_2d.yaml"), registry,
      {"time_step={mode: adaptive, max_dt: 0.005, courant: " + std::to_string(courant) + "}",
       "bodies[1].max=[1.0, 2.0]"});
  const std::size_t n0 = scene.world->particles.size();
  RunOptions options;
  options.duration = 1.0;
  SimulationRun run(scene, options);
  const RunSummary s = run.run();
  ASSERT_TRUE(s.completed) << s.failure;
  const Health h = check(*scene.world, Vec3(-0.11, -0.11, 0), Vec3(1.11, 2.0, 0));
  EXPECT_TRUE(h.finite);
  EXPECT_TRUE(h.inside);
  EXPECT_LE(h.max_speed, 10.0);
  EXPECT_EQ(scene.world->particles.size(), n0);
  EXPECT_LT(s.max_density_error, 0.5);
  // Any rollback is reported as an event.
  EXPECT_EQ(count_events(*scene.stepper, "rollback"), s.rollbacks);
}

INSTANTIATE_TEST_SUITE_P(Courant, DamBreakCourant, ::testing::Values(0.5, 1.0, 2.0));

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
