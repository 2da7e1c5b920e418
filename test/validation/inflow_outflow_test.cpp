// Inlet and outlet (effects/inflow_outflow.hpp) on blood through a straight 2D channel
// (config/scenes/channel_flow_2d.yaml): in a long run the particle count stays bounded and the
// flow rate out equals the flow rate in, which is the prescribed U H, steady and pulsatile.
// Tolerances: over a window T the channel's content is known to one column of particles
// (l0 H), so the two rates agree to about l0 / (U T) = 1.7 % over 0.6 s; the inlet creates its
// layers on the lattice, so its rate is U H to within that too (3 % allowed for both; measured
// steady: in = U H to 0.1 %, out = in to 0.1 %, 1,420-1,468 particles; pulsatile (5 % allowed
// for out = in, its content swings with the pulse): in -1.7 %, out -2.6 % of in). The count may
// vary by 5 % in steady flow.
#include "mps_sim/effects/inflow_outflow.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

struct Flow {
  double rate_in = 0.0, rate_out = 0.0;  // m^2/s over the window
  std::size_t fewest = 0, most = 0;      // fluid particles after the start-up
  double max_speed = 0.0;
  bool ran = false;  // the scene has its inflow and outflow (the callers assert on it)
};

Flow run(const std::vector<std::string>& overrides, double window_start, double end) {
  Scene scene = load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/channel_flow_2d.yaml",
                           EffectRegistry::builtin(), overrides);
  World& w = *scene.world;
  const auto* in = find_effect<Inflow>(scene.stepper->pipeline());
  const auto* out = find_effect<Outflow>(scene.stepper->pipeline());
  Flow f;
  if (in == nullptr || out == nullptr) {
    ADD_FAILURE() << "channel_flow_2d.yaml lost its inflow or outflow effect";
    return f;
  }
  f.ran = true;
  f.fewest = w.particles.size();
  double in0 = 0.0, out0 = 0.0, t0 = 0.0;
  bool started = false;
  while (w.time < end - 1e-9) {
    scene.stepper->step();
    if (!started && w.time >= window_start) {
      started = true;
      in0 = in->volume();
      out0 = out->volume();
      t0 = w.time;
    }
    if (w.time < 0.2) continue;
    const std::size_t n = w.count(ParticleKind::Fluid);
    f.fewest = std::min(f.fewest, n);
    f.most = std::max(f.most, n);
    for (const auto& v : w.particles.velocity) f.max_speed = std::max(f.max_speed, v.norm());
  }
  f.rate_in = (in->volume() - in0) / (w.time - t0);
  f.rate_out = (out->volume() - out0) / (w.time - t0);
  return f;
}

constexpr double kSpeed = 0.05, kWidth = 0.01;  // the scene's inlet

TEST(InflowOutflow, SteadyFlowInEqualsFlowOutAndTheCountStaysBounded) {
  const Flow f = run({}, 0.4, 1.0);
  ASSERT_TRUE(f.ran);
  std::printf(
      "steady: in %.4g, out %.4g m^2/s (U H = %.4g); fluid particles %zu..%zu; max speed "
      "%.3f m/s\n",
      f.rate_in, f.rate_out, kSpeed * kWidth, f.fewest, f.most, f.max_speed);
  EXPECT_NEAR(f.rate_in, kSpeed * kWidth, 0.03 * kSpeed * kWidth);
  EXPECT_NEAR(f.rate_out, f.rate_in, 0.03 * f.rate_in);
  EXPECT_LT(static_cast<double>(f.most - f.fewest), 0.05 * f.most);
  EXPECT_LT(f.max_speed, 4.0 * kSpeed);
}

// Pulsatile: u = U (1 + 0.5 sin(2 pi t / 0.3 s)); over two whole periods the mean rates agree.
TEST(InflowOutflow, PulsatileFlowInEqualsFlowOutOverWholePeriods) {
  const Flow f = run({"effects[2].amplitude=0.5", "effects[2].period=0.3"}, 0.4, 1.0);
  ASSERT_TRUE(f.ran);
  std::printf("pulsatile: in %.4g, out %.4g m^2/s; fluid particles %zu..%zu; max speed %.3f m/s\n",
              f.rate_in, f.rate_out, f.fewest, f.most, f.max_speed);
  EXPECT_NEAR(f.rate_in, kSpeed * kWidth, 0.03 * kSpeed * kWidth);
  EXPECT_NEAR(f.rate_out, f.rate_in, 0.05 * f.rate_in);
  EXPECT_LT(f.max_speed, 6.0 * kSpeed);
}

}  // namespace
}  // namespace mps
