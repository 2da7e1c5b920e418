// Hydrostatic pressure: water 0.5 m deep at rest in a tank; the pressure at depth h must be
// rho g h. Standard MPS pressure is noisy (the square lattice rearranges and single samples swing
// by +-50 %), so the gauge (a weighted mean over particles within re, the pressure_at probe) is
// averaged over t = 0.5..2 s, after the start-up transient. Measured: 2.7 % low at mid depth and
// 1-2 % at 0.4 m. Tolerance 6 %: the free surface, where p = 0 is imposed, sits about l0/2 =
// 0.0125 m above the top particles, i.e. up to 5 % of the 0.25 m depth.
#include <gtest/gtest.h>

#include "mps_sim/scene/scene.hpp"
#include "mps_sim/sim/simulation_run.hpp"

namespace mps {
namespace {

TEST(Hydrostatic, TimeAveragedPressureIsRhoGH) {
  const auto registry = EffectRegistry::builtin();
  Scene scene = load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/hydrostatic_2d.yaml",
                           registry);
  RunOptions options;
  options.duration = 2.0;
  SimulationRun run(scene, options);
  const RunSummary s = run.run();
  ASSERT_TRUE(s.completed) << s.failure;
  // Columns: time, p at depth 0.25 m, p at depth 0.40 m, ...
  ASSERT_EQ(run.probe_columns()[1], "p_depth_0.25");
  ASSERT_EQ(run.probe_columns()[2], "p_depth_0.40");
  double p25 = 0.0, p40 = 0.0;
  int n = 0;
  for (const auto& row : run.probe_rows()) {
    if (row[0] < 0.5) continue;
    p25 += row[1];
    p40 += row[2];
    ++n;
  }
  ASSERT_GT(n, 100);
  p25 /= n;
  p40 /= n;
  const double rho_g = 1000.0 * 9.81;
  EXPECT_NEAR(p25, rho_g * 0.25, 0.06 * rho_g * 0.25);
  EXPECT_NEAR(p40, rho_g * 0.40, 0.06 * rho_g * 0.40);
}

}  // namespace
}  // namespace mps
