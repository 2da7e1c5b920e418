// The tool wrench against Archimedes: a box tool held still with its lower 0.07 m in water at rest
// feels an upward force rho g A (A = 0.04 m x 0.07 m submerged, per metre of depth in 2D) =
// 27.47 N/m, and no net sideways force. Standard MPS pressure is noisy (instantaneous swings of
// tens of %), so the force is time-averaged over 0.5-2 s; measured 26.9 N/m (2 % low). The
// tolerance of 10 % leaves room for the noise of the average and the free surface, which is
// sharp only to about l0/2 (0.005 m of 0.07 m = 7 % of the depth).
// Also: the wrench is exactly zero while the tool is out of the water.
#include <gtest/gtest.h>

#include "mps_sim/app/simulation_run.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

const char* kScene = R"(
name: buoyancy
dimension: 2
spacing: 0.01
duration: 2.0
time_step: {mode: fixed, dt: 0.0005}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.3, 0.15]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0], max: [0.3, 0.3], fill: hollow,
     open: [+y]}
tools:
  - {name: probe, material: steel, shape: box, min: [-0.02, 0.0], max: [0.02, 0.1],
     pose: {position: [0.15, 0.08]}}
effects:
  - {type: gravity, g: [0.0, -9.81]}
probes:
  - {type: tool_wrench, name: probe, tool: probe}
output: {probe_every: 10}
)";

TEST(ToolWrench, SubmergedToolFeelsArchimedesBuoyancy) {
  const auto registry = EffectRegistry::builtin();
  Scene scene = load_scene_text(kScene, "buoyancy.yaml", registry);
  RunOptions options;
  options.duration = 2.0;
  SimulationRun run(scene, options);
  const RunSummary s = run.run();
  ASSERT_TRUE(s.completed) << s.failure;
  double fx = 0.0, fy = 0.0;
  int n = 0;
  for (const auto& row : run.probe_rows()) {
    if (row[0] < 0.5) continue;
    fx += row[1];
    fy += row[2];
    ++n;
  }
  fx /= n;
  fy /= n;
  const double expected = 1000.0 * 9.81 * 0.04 * 0.07;
  EXPECT_NEAR(fy, expected, 0.10 * expected);
  EXPECT_LT(std::abs(fx), 0.05 * expected);
}

TEST(ToolWrench, ZeroOutOfContact) {
  const auto registry = EffectRegistry::builtin();
  Scene scene =
      load_scene_text(kScene, "buoyancy.yaml", registry, {"tools[0].pose.position=[0.15, 0.2]"});
  RunOptions options;
  options.duration = 0.2;
  SimulationRun run(scene, options);
  ASSERT_TRUE(run.run().completed);
  for (const auto& row : run.probe_rows()) {
    EXPECT_EQ(row[1], 0.0);
    EXPECT_EQ(row[2], 0.0);
    EXPECT_EQ(row[3], 0.0);
  }
}

}  // namespace
}  // namespace mps
