// Two-way fluid-solid coupling: a closed elastic ring (a vessel's cross-section, plane strain,
// config/scenes/vessel_section_2d.yaml) lying on a support tool is squeezed by a jaw tool, once
// filled with blood and once empty.
//  - Filled, the blood's pressure rises as the jaw squeezes: the incompressible blood keeps the
//    enclosed area, so the ring cannot flatten without stretching its wall; the wall passes the
//    tools' push to the blood (wall moves blood) and the blood's pressure pushes the wall back.
//  - The jaw therefore meets a much stiffer ring than the empty one: at the same squeeze its
//    force is larger. The independent answer here is the empty ring (same wall, same motion).
// MPS pressure is noisy step to step (contact and wall motion excite it), so forces and pressure
// are compared as means over windows of the run (20 ms, about 60 steps each).
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

const std::string kScene = std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_section_2d.yaml";

struct Window {
  double force = 0.0, pressure = 0.0;
  int steps = 0;
};

// Means of the jaw's vertical force and of the blood's mean pressure over [0.06, 0.08), [0.08,
// 0.10) and [0.10, 0.12) s.
std::vector<Window> squeeze(bool filled) {
  std::vector<std::string> sets;
  if (!filled) sets.push_back("bodies[1].active=false");
  mps::Scene scene = mps::load_scene(kScene, mps::EffectRegistry::builtin(), sets);
  mps::World& w = *scene.world;
  const int jaw = w.tools.find("jaw");
  std::vector<Window> windows(3);
  while (w.time < 0.12 - 1e-9) {
    scene.stepper->step();
    const int k = static_cast<int>((w.time - 0.06) / 0.02);
    if (w.time < 0.06 || k > 2) continue;
    double p = 0.0;
    int n = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      if (w.particles.kind[i] != mps::ParticleKind::Fluid) continue;
      p += w.particles.pressure[i];
      ++n;
    }
    windows[k].force += w.tools.tool(jaw).wrench.force.y();
    windows[k].pressure += n > 0 ? p / n : 0.0;
    ++windows[k].steps;
  }
  for (auto& win : windows) {
    win.force /= win.steps;
    win.pressure /= win.steps;
  }
  return windows;
}

TEST(FilledRing, BloodPressureRisesAndPushesBackHarderThanEmpty) {
  const auto filled = squeeze(true);
  const auto empty = squeeze(false);
  for (std::size_t k = 0; k < filled.size(); ++k) {
    std::printf("window %zu: jaw force filled %.3g N/m, empty %.3g N/m; blood pressure %.4g Pa\n",
                k, filled[k].force, empty[k].force, filled[k].pressure);
  }
  // The jaw is pushed up (positive y) by the ring in both cases, harder each window, and filled
  // more than twice as hard as empty (measured ratios 2.8, 2.3 and 2.5).
  for (std::size_t k = 0; k < filled.size(); ++k) {
    EXPECT_GT(empty[k].force, 0.0);
    EXPECT_GT(filled[k].force, 2.0 * empty[k].force) << "window " << k;
  }
  EXPECT_GT(filled[2].force, filled[0].force);
  EXPECT_GT(empty[2].force, empty[0].force);
  // The pressure rises as the squeeze deepens, to the order of the jaw's push over its contact
  // width (a few N/m over about 1 cm: hundreds of Pa), and stays up while the jaw holds (it stops
  // at 0.1 s: the last window is the hold, where the pressure neither rises nor relaxes away).
  // Measured 0.4-0.6, 2.0-2.2 and 1.9-2.3 kPa in runs that differ only by rounding (summation
  // order of the bond and neighbour loops); the window means carry that much noise.
  EXPECT_GT(filled[0].pressure, 0.0);
  EXPECT_GT(filled[1].pressure, filled[0].pressure);
  EXPECT_GT(filled[2].pressure, 0.7 * filled[1].pressure);
  EXPECT_GT(filled[2].pressure, 1.3 * filled[0].pressure);
  EXPECT_GT(filled[2].pressure, 100.0);
}

}  // namespace
