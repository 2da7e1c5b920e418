// Hard case of the open boundaries: three simulated minutes of pulsatile flow
// through config/scenes/channel_flow_2d.yaml at l0 = 1 mm (180,000 steps of 1 ms; about 4 min on
// one core): the inlet drives u(t) = 0.05 (1 + 0.5 sin 2 pi t / 1 s) m/s, a pulse a second. It
// must keep every particle finite, the speed bounded, the particle count bounded, and account for
// every particle: the count is the initial one plus those the inlet created minus those the
// outlet released and those that left the domain. Over the last minute (whole periods) the
// outflow must equal the inflow: the channel's content is known to one column of particles,
// l0 H / (U H T) = 0.03 % over T = 60 s, and the pulse's phase at the window's ends to less;
// 1 % is allowed. Measured: 88,400 created, 88,507 released, none lost, no rollback; in
// 4.912e-4 m^2/s (U H - 1.8 %: the layers enter on the lattice), out = in to 0.01 %; 267-364 of
// the 400 blood particles of the start (the outlet has no pressure condition: the column behind it
// thins when the pulse slows); max speed 0.14 m/s (4.5 min while the machine was shared).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "mps_sim/effects/inflow_outflow.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

TEST(PulsatileLongRun, ThreeMinutesStayBoundedAndAccountForEveryParticle) {
  constexpr double kEnd = 180.0, kWindowStart = 120.0, kSpacing = 0.001;
  mps::Scene scene =
      mps::load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/channel_flow_2d.yaml",
                      mps::EffectRegistry::builtin(),
                      {"spacing=0.001", "time_step.max_dt=0.001", "effects[2].amplitude=0.5",
                       "effects[2].period=1.0"});
  mps::World& w = *scene.world;
  const auto* in = mps::find_effect<mps::Inflow>(scene.stepper->pipeline());
  const auto* out = mps::find_effect<mps::Outflow>(scene.stepper->pipeline());
  ASSERT_TRUE(in != nullptr && out != nullptr);
  const std::size_t initial = w.particles.size();
  const std::size_t initial_fluid = w.count(mps::ParticleKind::Fluid);
  std::size_t left = 0, released = 0, fewest = initial_fluid, most = 0;
  double in0 = 0.0, out0 = 0.0, max_speed = 0.0, max_density_error = 0.0;
  bool finite = true, windowed = false;
  int rollbacks = 0;
  std::int64_t steps = 0;
  while (w.time < kEnd - 1e-9 && finite) {
    const mps::StepReport r = scene.stepper->step();
    ++steps;
    left += r.particles_left;
    released += r.particles_released;
    rollbacks += r.rollbacks;
    max_speed = std::max(max_speed, r.max_speed);
    if (w.time > 1.0) {
      max_density_error = std::max(max_density_error, r.max_density_error);
      const std::size_t n = w.count(mps::ParticleKind::Fluid);
      fewest = std::min(fewest, n);
      most = std::max(most, n);
    }
    if (!windowed && w.time >= kWindowStart - 1e-9) {
      windowed = true;
      in0 = in->volume();
      out0 = out->volume();
    }
    if (steps % 1000 == 0) {
      for (std::size_t i = 0; i < w.particles.size(); ++i) {
        finite =
            finite && w.particles.position[i].allFinite() && w.particles.velocity[i].allFinite();
      }
    }
  }
  const double cell = kSpacing * kSpacing;  // the volume (area) of one particle
  const auto created = static_cast<std::size_t>(std::lround(in->volume() / cell));
  const auto out_count = static_cast<std::size_t>(std::lround(out->volume() / cell));
  const double rate_in = (in->volume() - in0) / (kEnd - kWindowStart);
  const double rate_out = (out->volume() - out0) / (kEnd - kWindowStart);
  std::printf(
      "%lld steps, %d rollbacks; %zu created, %zu released at the outlet, %zu left the domain; "
      "blood particles %zu-%zu (start %zu); in %.5g, out %.5g m^2/s over the last minute (U H = "
      "%.5g); max speed %.3g m/s, max density error %.3g\n",
      static_cast<long long>(steps), rollbacks, created, released, left, fewest, most,
      initial_fluid, rate_in, rate_out, 0.05 * 0.01, max_speed, max_density_error);
  EXPECT_TRUE(finite);
  EXPECT_GE(w.time, kEnd - 1e-9);
  EXPECT_EQ(out_count, released) << "the outlet's volume and the released particles disagree";
  EXPECT_EQ(w.particles.size(), initial + created - released - left) << "particles unaccounted for";
  EXPECT_EQ(left, 0u) << "blood left through the walls";
  // Bounded: the pulse swings the content by its compressibility and the lattice layers (the 2D
  // run at 0.5 mm swung 1,147-1,395 of 1,600); never empty, never piling up.
  EXPECT_GT(fewest, initial_fluid / 2);
  EXPECT_LT(most, initial_fluid * 3 / 2);
  EXPECT_NEAR(rate_in, 0.05 * 0.01, 0.03 * 0.05 * 0.01);  // the mean of the pulse is U H
  EXPECT_NEAR(rate_out, rate_in, 0.01 * rate_in);
  EXPECT_LT(max_speed, 4 * 0.075);  // a few times the peak inlet speed
  EXPECT_LT(max_density_error, 0.2);
  EXPECT_LT(rollbacks, 10);
}

}  // namespace
