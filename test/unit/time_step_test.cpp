// The adaptive time step's Courant bound counts the tools: the 2D tool press
// (config/scenes/tool_press_2d.yaml, l0 = 10 mm, Courant 0.2) with max_dt raised to 5 ms and its
// probe driven down at 2 m/s towards still water (it stays above the water here). The water is at
// rest, so only the probe's speed can bound the step: from the second step (the probe's velocity
// is its last step's motion) dt = 0.2 l0 / (2 m/s) = 1 ms, bound "courant". Without the tool in
// the bound the step would be max_dt, 5 ms, and the probe would sweep a whole spacing per step.
#include <gtest/gtest.h>

#include <string>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

TEST(TimeStep, TheCourantBoundCountsTheTools) {
  Scene s = load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/tool_press_2d.yaml",
                       EffectRegistry::builtin(),
                       {"time_step.max_dt=0.005", "tools[0].max_speed=3.0",
                        "tools[0].pose.position=[0.15, 0.25]",
                        "tools[0].trajectory=[{t: 0.1, position: [0.15, 0.05]}]"});
  s.stepper->step();  // the probe starts at rest
  for (int k = 0; k < 3; ++k) {
    const StepReport r = s.stepper->step();
    EXPECT_EQ(r.dt_bound, "courant");
    EXPECT_NEAR(r.dt, 0.2 * 0.01 / 2.0, 1e-9);
  }
}

}  // namespace
}  // namespace mps
