// Hard case of rupture on config/scenes/vessel_section_2d.yaml: the blood-filled ring
// squeezed by the jaw with rupture_strain 0.05, so that its wall tears under the tools and the
// blood pours out. It must run to the end: every particle finite, every particle that is gone
// accounted for (removed when it left the domain, with particles_left_domain events), the wall
// tearing for good (broken bonds never heal: damage only grows), and the step count bounded
// (torn debris thrown out of the domain is removed instead of stretching the neighbour grid and
// the time step; measured 1,716 steps against 528 untorn). It runs with both integrators of the
// wall: explicit sub-steps, and the implicit step (rupture checked on each converged step, the
// step solved again without the broken bonds) at fluid steps of up to 2 ms.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

class VesselRupture : public testing::TestWithParam<std::string> {};

TEST_P(VesselRupture, TornVesselRunsToTheEndAndAccountsForEveryParticle) {
  std::vector<std::string> sets = {"effects[0].rupture_strain=0.05"};
  if (GetParam() == "implicit") {
    sets.push_back("effects[0].integrator=implicit");
    sets.push_back("time_step.max_dt=0.002");
  }
  mps::Scene scene =
      mps::load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_section_2d.yaml",
                      mps::EffectRegistry::builtin(), sets);
  mps::World& w = *scene.world;
  const mps::Elasticity* elasticity = nullptr;
  for (const auto& e : scene.stepper->pipeline()) {
    if (auto* el = dynamic_cast<const mps::Elasticity*>(e.get())) elasticity = el;
  }
  ASSERT_NE(elasticity, nullptr);
  const std::size_t before = w.particles.size();
  std::size_t left = 0, broken = 0;
  int steps = 0;
  bool monotone = true;
  while (w.time < 0.12 - 1e-9 && steps < 20000) {
    const mps::StepReport r = scene.stepper->step();
    left += r.particles_left;
    ++steps;
    monotone = monotone && elasticity->broken_bonds() >= broken;
    broken = elasticity->broken_bonds();
  }
  std::size_t ruptured = 0, removed_events = 0;
  for (const auto& e : scene.stepper->events().all()) {
    if (e.type == "wall_ruptured") ruptured += static_cast<std::size_t>(e.value);
    if (e.type == "particles_left_domain") removed_events += static_cast<std::size_t>(e.value);
  }
  std::printf("%d steps, %zu of %zu bonds broken (%zu by strain), %zu particles left the domain\n",
              steps, broken, elasticity->bonds(), ruptured, left);
  EXPECT_GE(w.time, 0.12 - 1e-9) << "did not reach the end";
  EXPECT_LT(steps, 6000);
  EXPECT_GT(ruptured, 10u) << "the wall did not tear";
  EXPECT_TRUE(monotone) << "broken bonds healed";
  EXPECT_LE(ruptured, broken);  // the rest broke with particles that left the domain
  EXPECT_EQ(w.particles.size() + left, before);
  EXPECT_EQ(removed_events, left);
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    EXPECT_TRUE(w.particles.position[i].allFinite() && w.particles.velocity[i].allFinite())
        << "particle " << i;
    if (HasFailure()) break;
  }
}

INSTANTIATE_TEST_SUITE_P(Integrators, VesselRupture, testing::Values("explicit", "implicit"),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
