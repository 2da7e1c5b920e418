// Hard case: forced rollbacks of the stepper, on the 2D dam break (config/scenes/dam_break_2d.yaml,
// l0 = 0.025 m, fixed dt = 1 ms).
//  1. stability.max_courant = 0.05 (the default is 0.5): once the water moves faster than
//     0.05 l0 / dt = 1.25 m/s (t ~ 0.13 s) a step of 1 ms is too long, so the stepper must roll
//     it back, say so (a "rollback" event per rollback), retry with half the step, and go on;
//     dt then grows back. Every accepted step keeps max|u| dt / l0 <= 0.05. The physics must not
//     suffer: measured (t = 0.3 s): 815 steps, 92 rollbacks, front x = 0.8415 m against 0.8355 m
//     for the plain run (+0.7 %; the smaller steps are slightly less dissipative); max speed
//     3.44 vs 3.40 m/s. Tolerance: front within 3 % (about l0) of the plain run.
//  2. With max_rollbacks = 0 the first step that is too long cannot be retried: the stepper
//     throws SimulationFailure with a one-line reason, and the world is the last good state
//     (every particle's position and velocity as before the step, same time and step number,
//     all finite).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <map>
#include <string>
#include <vector>

#include "mps_sim/app/simulation_run.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

std::string dam_break() {
  return std::string(MPS_SOURCE_DIR) + "/config/scenes/dam_break_2d.yaml";
}

double front_x(const World& w) {
  double x = -1e300;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if (w.particles.kind[i] == ParticleKind::Fluid) x = std::max(x, w.particles.position[i].x());
  }
  return x;
}

int count_events(const Stepper& s, const std::string& type) {
  int n = 0;
  for (const auto& e : s.events().all()) n += e.type == type ? 1 : 0;
  return n;
}

TEST(Rollback, ForcedRollbacksRecoverAndKeepThePhysics) {
  const auto registry = EffectRegistry::builtin();
  const double duration = 0.3;

  Scene plain = load_scene(dam_break(), registry, {"time_step={mode: fixed, dt: 0.001}"});
  RunOptions options;
  options.duration = duration;
  const RunSummary sp = SimulationRun(plain, options).run();
  ASSERT_TRUE(sp.completed) << sp.failure;
  ASSERT_EQ(sp.rollbacks, 0);

  Scene scene = load_scene(dam_break(), registry,
                           {"time_step={mode: fixed, dt: 0.001}", "stability.max_courant=0.05"});
  ASSERT_DOUBLE_EQ(scene.stepper->settings().stability.max_courant, 0.05);
  const World& w = *scene.world;
  double min_dt = 1.0, max_courant = 0.0, max_dt_after_min = 0.0, max_speed = 0.0;
  int rollback_steps = 0;
  const RunSummary s = SimulationRun(scene, options).run([&](const StepReport& r) {
    if (r.rollbacks > 0) {
      ++rollback_steps;
      EXPECT_LT(r.dt, 0.001);
      EXPECT_EQ(r.dt_bound, "rollback");
    }
    if (r.dt < min_dt) {
      min_dt = r.dt;
      max_dt_after_min = 0.0;
    }
    max_dt_after_min = std::max(max_dt_after_min, r.dt);
    max_courant = std::max(max_courant, r.max_speed * r.dt / w.spacing);
    max_speed = std::max(max_speed, r.max_speed);
    return true;
  });
  std::cout << "[rollback] steps " << s.steps << " (plain run " << sp.steps << "), rollbacks "
            << s.rollbacks << " in " << rollback_steps << " steps, dt min " << min_dt
            << ", max accepted Courant " << max_courant << ", front " << front_x(w) << " m (plain "
            << front_x(*plain.world) << " m), max speed " << max_speed << "\n";

  ASSERT_TRUE(s.failure.empty()) << s.failure;
  EXPECT_TRUE(s.completed);
  EXPECT_GE(w.time, duration - 1e-12);
  EXPECT_LT(w.time, duration + 0.001);
  EXPECT_GT(s.rollbacks, 0);
  EXPECT_GT(s.steps, sp.steps);  // the forced run takes smaller steps
  EXPECT_EQ(count_events(*scene.stepper, "rollback"), s.rollbacks);
  for (const auto& e : scene.stepper->events().all()) {
    if (e.type != "rollback") continue;
    EXPECT_NE(e.message.find("rolled back"), std::string::npos) << e.message;
    EXPECT_EQ(e.message.find('\n'), std::string::npos);
  }
  EXPECT_LE(max_courant, 0.05 * (1 + 1e-12));
  EXPECT_GT(max_dt_after_min, min_dt);  // the step grows back after its smallest value
  EXPECT_NEAR(front_x(w) / front_x(*plain.world), 1.0, 0.03);
  EXPECT_LT(max_speed, 2.0 * std::sqrt(2.0 * 9.81 * 0.5));
}

TEST(Rollback, UnrecoverableStepThrowsWithTheLastGoodState) {
  const auto registry = EffectRegistry::builtin();
  Scene scene = load_scene(
      dam_break(), registry,
      {"time_step={mode: fixed, dt: 0.001}", "stability={max_courant: 0.05, max_rollbacks: 0}"});
  World& w = *scene.world;
  struct State {
    Vec3 x, u;
  };
  std::map<std::int64_t, State> before;
  double t_before = 0.0;
  std::int64_t step_before = 0;
  bool failed = false;
  std::string what;
  for (int k = 0; k < 2000 && !failed; ++k) {
    before.clear();
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      before[w.particles.id[i]] = {w.particles.position[i], w.particles.velocity[i]};
    }
    t_before = w.time;
    step_before = w.step;
    try {
      scene.stepper->step();
    } catch (const SimulationFailure& e) {
      failed = true;
      what = e.what();
    }
  }
  ASSERT_TRUE(failed) << "max_courant 0.05 at dt = 1 ms should fail once u > 1.25 m/s";
  std::cout << "[rollback] failure at t = " << w.time << " s: " << what << "\n";
  EXPECT_GT(t_before, 0.05);  // it ran normally first
  EXPECT_NE(what.find("rollbacks"), std::string::npos) << what;
  EXPECT_EQ(what.find('\n'), std::string::npos);
  EXPECT_EQ(count_events(*scene.stepper, "rollback"), 1);
  EXPECT_EQ(w.time, t_before);
  EXPECT_EQ(w.step, step_before);
  ASSERT_EQ(w.particles.size(), before.size());
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const auto it = before.find(w.particles.id[i]);
    ASSERT_NE(it, before.end());
    EXPECT_EQ(w.particles.position[i], it->second.x) << "particle " << w.particles.id[i];
    EXPECT_EQ(w.particles.velocity[i], it->second.u) << "particle " << w.particles.id[i];
    EXPECT_TRUE(w.particles.position[i].allFinite() && w.particles.velocity[i].allFinite());
    EXPECT_TRUE(std::isfinite(w.particles.pressure[i]));
  }
}

}  // namespace
}  // namespace mps
