// The aorta scene (config/scenes/aorta.yaml) at the chapter's size, shortened to
// 0.05 s with its cut moved to t = 0.02 s so that it fits the default test run (55 s on 2
// threads): the patient-geometry path builds the chapter's particle counts (15,000 vessel and
// 7,000 blood particles there), blood enters at the root and leaves at the bottom while both
// tools press the wall, and the cut opens the wall. It must keep every particle finite, the
// blood's speed bounded, and account for every particle: the count is the initial one plus those
// the inlet created minus those the outlet released and those that left the domain.
// Measured: 208 created, 156 released, none lost, 822 bonds cut, no rollback, max speed 0.18 m/s.
// The full scene (0.3 s, the cut at 0.1 s, bleeding) is run by mps_run; see docs/bleeding.md.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "mps_sim/effects/inflow_outflow.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

TEST(Aorta, ChapterSizeFlowsPressedAndCutAccountingForEveryParticle) {
  constexpr double kEnd = 0.05;
  mps::Scene scene = mps::load_scene(
      std::string(MPS_SOURCE_DIR) + "/config/scenes/aorta.yaml", mps::EffectRegistry::builtin(),
      {"effects[1].cuts=[{t: 0.02, point: [0.0103, 0.0178, 0.0], radius: 0.0025}]"});
  mps::World& w = *scene.world;
  const std::size_t blood = w.count(mps::ParticleKind::Fluid);
  const std::size_t vessel = w.count(mps::ParticleKind::Solid);
  std::printf("aorta: %zu blood, %zu elastic wall particles\n", blood, vessel);
  EXPECT_NEAR(static_cast<double>(blood), 7000.0, 700.0);
  EXPECT_NEAR(static_cast<double>(vessel), 15000.0, 1500.0);

  const auto* in = mps::find_effect<mps::Inflow>(scene.stepper->pipeline());
  const auto* out = mps::find_effect<mps::Outflow>(scene.stepper->pipeline());
  ASSERT_TRUE(in != nullptr && out != nullptr);
  const std::size_t initial = w.particles.size();
  std::size_t left = 0, released = 0;
  double max_speed = 0.0;
  int rollbacks = 0;
  while (w.time < kEnd - 1e-9) {
    const mps::StepReport r = scene.stepper->step();
    left += r.particles_left;
    released += r.particles_released;
    rollbacks += r.rollbacks;
    max_speed = std::max(max_speed, r.max_speed);
  }
  bool finite = true;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    finite = finite && w.particles.position[i].allFinite() && w.particles.velocity[i].allFinite();
  }
  std::size_t cuts = 0;
  double cut_bonds = 0.0;
  for (const auto& e : scene.stepper->events().all()) {
    if (e.type != "wall_cut") continue;
    ++cuts;
    cut_bonds += e.value;
  }
  const double cell = std::pow(w.spacing, 3);
  const auto created = static_cast<std::size_t>(std::lround(in->volume() / cell));
  std::printf(
      "%zu created, %zu released, %zu left the domain, %d rollbacks, max speed %.3g m/s, %.0f "
      "bonds cut\n",
      created, released, left, rollbacks, max_speed, cut_bonds);
  EXPECT_TRUE(finite);
  EXPECT_EQ(cuts, 1u);
  EXPECT_GT(cut_bonds, 100.0) << "the cut missed the wall";
  EXPECT_GT(created, 0u) << "no blood entered";
  EXPECT_GT(released, 0u) << "no blood left through the outlet";
  EXPECT_EQ(static_cast<std::size_t>(std::lround(out->volume() / cell)), released);
  EXPECT_EQ(w.particles.size(), initial + created - released - left) << "particles unaccounted for";
  // The inlet drives 0.15 m/s at its peak and the tools move at 40 mm/s; the cut's loose wall
  // particles are pushed out by the blood. 2 m/s bounds them; a blow-up goes far beyond.
  EXPECT_LT(max_speed, 2.0);
}

}  // namespace
