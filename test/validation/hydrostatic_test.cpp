// Hydrostatic tank (config/scenes/hydrostatic_2d.yaml): water 0.5 m deep at rest in a 0.5 m wide
// tank. The independent answer is hydrostatics, p(depth h) = rho g h, and dp/dy = -rho g.
//
// Why time averages, and why these tolerances (all measured on this engine, l0 = 0.025 m,
// dt = 1 ms, standard MPS: density source term, relaxation 0.2, minimum-pressure gradient):
//  - Standard MPS pressure is noisy: the instantaneous pressure_at probe at depth 0.25 m swings
//    between 190 and 7200 Pa around rho g h = 2452.5 Pa. The square start lattice is not stable in
//    MPS: it rearranges from t ~ 0.3 s on, the fluid keeps a small "boiling" motion (kinetic
//    energy ~ 1 % of the potential-energy scale) and the free surface rises by up to ~l0 as the
//    packing loosens. So the pressure is averaged over a window after that transient,
//    0.5 s <= t <= 2 s (1500 steps).
//  - Measured time averages over that window: depth 0.25 m: 2463 Pa (+0.43 %), depth 0.40 m:
//    3963 Pa (+1.0 %). The run is deterministic (the same to the last digit with 1 or 2 threads),
//    but any change to the engine gives another realisation of the noise: the statistical
//    uncertainty of the average, from the scatter of 0.1 s block means (std 92-126 Pa over 15
//    blocks), is 1.0-1.3 % (1 sigma; an earlier engine version gave +1.07 % and +0.98 %). The
//    window 1-3 s gives +2.3 % and +2.1 %, because the loosened packing raises the mean surface.
//    Tolerance 5 %: ~4 sigma of the noise of the average, and above the slow drift.
//  - The vertical pressure gradient, least-squares fitted over the interior fluid particles of
//    each step and time-averaged, is a second check that does not depend on where exactly the
//    free surface is (MPS puts p = 0 on the top particle row, l0/2 below the water's top):
//    measured -9859 Pa/m (+0.50 %) for this window, -0.9 % for 0.3-1 s and +1.4 % for 1-3 s.
//    Tolerance 3 %.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "mps_sim/app/simulation_run.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

constexpr double kRho = 1000.0;
constexpr double kG = 9.81;
constexpr double kWaterHeight = 0.5;  // water body: box [0, 0.5] x [0, 0.5]
constexpr double kWindowStart = 0.5;  // s, after the lattice rearrangement
constexpr double kDuration = 2.0;     // s

std::size_t column(const SimulationRun& run, const std::string& name) {
  const auto& c = run.probe_columns();
  const auto it = std::find(c.begin(), c.end(), name);
  EXPECT_NE(it, c.end()) << "no probe column " << name;
  return static_cast<std::size_t>(it - c.begin());
}

TEST(HydrostaticTank2D, TimeAveragedPressureIsRhoGH) {
  const auto registry = EffectRegistry::builtin();
  Scene scene = load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/hydrostatic_2d.yaml",
                           registry, {"output.probe_every=1"});
  const World& w = *scene.world;
  ASSERT_DOUBLE_EQ(w.spacing, 0.025);

  RunOptions options;
  options.duration = kDuration;
  SimulationRun run(scene, options);

  // Own estimate, independent of the probes: least-squares slope dp/dy over interior fluid
  // particles (not on the free surface) between 0.05 m and 0.40 m height, every step.
  double slope_sum = 0.0;
  int slope_samples = 0;
  const RunSummary s = run.run([&](const StepReport&) {
    if (w.time < kWindowStart - 1e-12) return true;
    const auto& p = w.particles;
    double sy = 0, sp = 0, syy = 0, syp = 0;
    int m = 0;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] != ParticleKind::Fluid || p.on_surface[i]) continue;
      const double y = p.position[i].y();
      if (y < 0.05 || y > 0.40) continue;
      sy += y;
      sp += p.pressure[i];
      syy += y * y;
      syp += y * p.pressure[i];
      ++m;
    }
    if (m > 10) {
      slope_sum += (m * syp - sy * sp) / (m * syy - sy * sy);
      ++slope_samples;
    }
    return true;
  });
  ASSERT_TRUE(s.completed) << s.failure;
  ASSERT_GT(slope_samples, 1000);

  // The scene's pressure_at probes sit at y = 0.25 m and y = 0.10 m; the water fills [0, 0.5] m.
  struct Gauge {
    const char* column;
    double y;
    double tolerance;
    double depth() const { return kWaterHeight - y; }
  };
  const Gauge gauges[] = {{"p_depth_0.25", 0.25, 0.05}, {"p_depth_0.40", 0.10, 0.05}};
  for (const auto& g : gauges) {
    const std::size_t k = column(run, g.column);
    double sum = 0.0, lo = 1e300, hi = -1e300;
    int n = 0;
    for (const auto& row : run.probe_rows()) {
      if (row[0] < kWindowStart - 1e-12) continue;
      ASSERT_TRUE(std::isfinite(row[k]));
      sum += row[k];
      lo = std::min(lo, row[k]);
      hi = std::max(hi, row[k]);
      ++n;
    }
    ASSERT_GT(n, 1000);
    const double mean = sum / n;
    const double exact = kRho * kG * g.depth();
    std::cout << "[hydrostatic] depth " << g.depth() << " m: mean " << mean << " Pa, exact "
              << exact << " Pa, error " << 100.0 * (mean / exact - 1.0) << " % (instantaneous "
              << lo << " .. " << hi << " Pa, " << n << " samples)\n";
    EXPECT_NEAR(mean / exact, 1.0, g.tolerance) << g.column;
  }

  const double slope = slope_sum / slope_samples;
  std::cout << "[hydrostatic] dp/dy " << slope << " Pa/m, exact " << -kRho * kG << " Pa/m, error "
            << 100.0 * (-slope / (kRho * kG) - 1.0) << " %\n";
  EXPECT_NEAR(-slope / (kRho * kG), 1.0, 0.03);
}

}  // namespace
}  // namespace mps
