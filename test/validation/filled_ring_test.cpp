// Two-way fluid-solid coupling: a closed elastic ring (a vessel's cross-section, plane strain,
// config/scenes/vessel_section_2d.yaml: 20 mm across, 3 mm wall, blood inside, no gravity) lying
// on a support tool is squeezed 3 mm by a jaw tool in 0.1 s and held, once filled with blood and
// once empty. Forces and pressures are means over windows of 20 ms (about 60 steps: MPS pressure
// and contact forces are noisy step to step): [0.06, 0.08), [0.08, 0.10) s (the squeeze) and
// [0.12, 0.16) s (the hold, from 20 ms after the jaw stops: in the first 20 ms after the stop the
// ring and its blood still swing, up to 22 % between the two tools' forces in runs that differ
// only by rounding; the hold's 40 ms mean spans that swing). Independent answers, from statics:
//  - Newton's third law on the ring and its blood: with no gravity and the ring nearly at rest in
//    the hold, the support pushes up what the jaw pushes down, F_support = -F_jaw. Budget: the
//    ring's and blood's momentum change (0.34 kg/m decelerating by ~0.75 m/s^2 as the jaw stops:
//    2 % of the force) and the noise of a 20 ms mean of contact and pressure forces (5-8 % between
//    windows); tolerance 10 %.
//  - Hydrostatics without gravity: in the hold the blood is at rest, so its pressure is uniform;
//    the mean pressures of the lumen's upper and lower halves agree within the noise of their
//    20 ms means, 5 %.
//  - The blood carries the difference: cut the filled ring through its centre; the jaw's force
//    balances the blood's pressure on the cut, p w (w the lumen's width there, at most 16 mm once
//    squeezed: 14 mm and the bulge), plus the wall's own vertical force across the cut. The blood's
//    pressure stretches the ring's sides in hoop tension, so the wall carries no more than in the
//    empty ring, and p w >= F_filled - F_empty: p >= (F_filled - F_empty) / 16 mm.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

const std::string kScene = std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_section_2d.yaml";

struct Window {
  double force = 0.0, support = 0.0;                // y forces on the jaw and the support, N/m
  double pressure = 0.0, upper = 0.0, lower = 0.0;  // blood: mean, upper and lower half, Pa
  int steps = 0;
};

// Means over [0.06, 0.08), [0.08, 0.10) and [0.12, 0.16) s.
constexpr double kWindowStart[] = {0.06, 0.08, 0.12};
constexpr double kWindowEnd[] = {0.08, 0.10, 0.16};
constexpr double kEnd = 0.16;
std::vector<Window> squeeze(bool filled) {
  std::vector<std::string> sets;
  if (!filled) sets.push_back("bodies[1].active=false");
  mps::Scene scene = mps::load_scene(kScene, mps::EffectRegistry::builtin(), sets);
  mps::World& w = *scene.world;
  const int jaw = w.tools.find("jaw");
  const int support = w.tools.find("support");
  std::vector<Window> windows(3);
  while (w.time < kEnd - 1e-9) {
    scene.stepper->step();
    int k = -1;
    for (int c = 0; c < 3; ++c) {
      if (w.time >= kWindowStart[c] && w.time < kWindowEnd[c]) k = c;
    }
    if (k < 0) continue;
    double p = 0.0, upper = 0.0, lower = 0.0;
    int n = 0, n_upper = 0;
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      if (w.particles.kind[i] != mps::ParticleKind::Fluid) continue;
      const double pi = w.particles.pressure[i];
      p += pi;
      ++n;
      if (w.particles.position[i].y() > 0.0) {
        upper += pi;
        ++n_upper;
      } else {
        lower += pi;
      }
    }
    windows[k].force += w.tools.tool(jaw).wrench.force.y();
    windows[k].support += w.tools.tool(support).wrench.force.y();
    windows[k].pressure += n > 0 ? p / n : 0.0;
    windows[k].upper += n_upper > 0 ? upper / n_upper : 0.0;
    windows[k].lower += n > n_upper ? lower / (n - n_upper) : 0.0;
    ++windows[k].steps;
  }
  for (auto& win : windows) {
    for (double* x : {&win.force, &win.support, &win.pressure, &win.upper, &win.lower}) {
      *x /= win.steps;
    }
  }
  return windows;
}

TEST(FilledRing, StaticsOfTheSqueezedRingAndItsBlood) {
  const auto filled = squeeze(true);
  const auto empty = squeeze(false);
  for (std::size_t k = 0; k < filled.size(); ++k) {
    std::printf(
        "window %zu: jaw force filled %.3g N/m (support %.3g), empty %.3g N/m (support "
        "%.3g); blood pressure %.4g Pa (upper half %.4g, lower %.4g)\n",
        k, filled[k].force, filled[k].support, empty[k].force, empty[k].support, filled[k].pressure,
        filled[k].upper, filled[k].lower);
  }
  ASSERT_EQ(filled.size(), 3u);
  const Window& hold = filled[2];
  const Window& hold_empty = empty[2];
  // The jaw is pushed up (positive y), the support down.
  ASSERT_GT(hold.force, 0.0);
  ASSERT_GT(hold_empty.force, 0.0);
  EXPECT_NEAR(hold.support, -hold.force, 0.10 * hold.force) << "Newton's third law, filled";
  EXPECT_NEAR(hold_empty.support, -hold_empty.force, 0.10 * hold_empty.force)
      << "Newton's third law, empty";
  EXPECT_NEAR(hold.upper, hold.lower, 0.05 * hold.pressure) << "uniform blood pressure, hold";
  const double lumen_width = 0.016;  // m, the widest the squeezed lumen gets at its centre
  EXPECT_GT(hold.pressure, (hold.force - hold_empty.force) / lumen_width)
      << "the blood carries the filled ring's extra force";
  EXPECT_GT(hold.force, hold_empty.force) << "the blood stiffens the ring";
  // The squeeze raises the blood's pressure: the first window is early in the squeeze.
  EXPECT_GT(filled[1].pressure, filled[0].pressure);
}

}  // namespace
