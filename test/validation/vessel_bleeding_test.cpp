// Rupture and bleeding on config/scenes/vessel_cut_2d.yaml: the blood-filled elastic
// ring on its support, squeezed by the jaw to a depth and held, cut through its side at t = 0.05 s
// during the hold.
//  - "Blood inside an intact, pressurised vessel never leaks": at the deepest squeeze, without the
//    cut, no blood particle leaks (leaked_volume stays 0, no bleeding event) over the whole run.
//  - "A cut in a pressurised vessel bleeds at a rate that grows with the inside pressure": at
//    three squeeze depths (1, 2.5 and 4 mm) the blood's mean pressure before the cut grows, and so
//    does the leak rate over the 20 ms after the cut, by a clear margin each time.
//  - The wall ruptures where it is strained beyond rupture_strain: squeezing vessel_section_2d
//    with rupture_strain 0.05 breaks bonds (wall_ruptured) under the tools, where the ring bends
//    most, while 0.2 breaks none over the same squeeze.
// The independent answers are the physics' direction (pressure drives the flow out of the breach;
// no breach, no way out) and the particle count itself (each leaked particle is l0^2 of blood).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/effects/bleeding.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

const std::string kScene = std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_cut_2d.yaml";
constexpr double kCut = 0.05, kWindow = 0.02;

struct Bleed {
  double pressure = 0.0;       // mean blood pressure over [0.04, 0.05) s (the hold, before the cut)
  double leaked_at_cut = 0.0;  // m^2 at the cut
  double rate = 0.0;           // m^2/s over [cut, cut + window]
  double leaked_at_end = 0.0;  // m^2 at the end of the run
  int bleeding_events = 0;
};

Bleed squeeze(double depth, bool cut, double until) {
  const double jaw = 0.0105 - depth;  // the jaw's frame starts 0.5 mm above the ring
  std::vector<std::string> sets = {"tools[1].trajectory=[{t: 0.04, position: [0.0, " +
                                   std::to_string(jaw) + "]}, {t: 0.1, position: [0.0, " +
                                   std::to_string(jaw) + "]}]"};
  if (!cut) sets.push_back("effects[0].cuts=[]");
  mps::Scene scene = mps::load_scene(kScene, mps::EffectRegistry::builtin(), sets);
  mps::World& w = *scene.world;
  const mps::Bleeding* bleeding = mps::Bleeding::of(scene.stepper->pipeline());
  EXPECT_NE(bleeding, nullptr);
  Bleed r;
  int samples = 0;
  bool at_cut = false, at_window = false;
  while (w.time < until - 1e-9) {
    scene.stepper->step();
    if (w.time >= 0.04 && w.time < kCut) {
      double p = 0.0;
      int n = 0;
      for (std::size_t i = 0; i < w.particles.size(); ++i) {
        if (w.particles.kind[i] != mps::ParticleKind::Fluid) continue;
        p += w.particles.pressure[i];
        ++n;
      }
      r.pressure += p / n;
      ++samples;
    }
    if (!at_cut && w.time >= kCut) {
      at_cut = true;
      r.leaked_at_cut = bleeding->leaked_volume();
    }
    if (!at_window && w.time >= kCut + kWindow) {
      at_window = true;
      r.rate = (bleeding->leaked_volume() - r.leaked_at_cut) / kWindow;
    }
  }
  r.pressure /= samples;
  r.leaked_at_end = bleeding->leaked_volume();
  for (const auto& e : scene.stepper->events().all()) {
    r.bleeding_events += e.type.rfind("bleeding", 0) == 0;
  }
  return r;
}

TEST(VesselBleeding, IntactPressurisedVesselNeverLeaks) {
  const Bleed r = squeeze(0.004, false, 0.1);
  std::printf("intact, 4 mm squeeze: blood pressure %.4g Pa, leaked %.3g m^2, %d bleeding events\n",
              r.pressure, r.leaked_at_end, r.bleeding_events);
  EXPECT_GT(r.pressure, 1000.0);  // pressurised (measured 2.9 kPa)
  EXPECT_EQ(r.leaked_at_end, 0.0);
  EXPECT_EQ(r.bleeding_events, 0);
}

TEST(VesselBleeding, CutBleedsFasterAtHigherPressure) {
  const double depths[] = {0.001, 0.0025, 0.004};
  std::vector<Bleed> runs;
  for (const double d : depths) {
    runs.push_back(squeeze(d, true, kCut + kWindow));
    std::printf(
        "cut, %.1f mm squeeze: blood pressure %.4g Pa, leak rate %.3g m^2/s (%.1f particles "
        "in %.0f ms)\n",
        1e3 * d, runs.back().pressure, runs.back().rate, runs.back().rate * kWindow / 1e-6,
        1e3 * kWindow);
  }
  for (std::size_t k = 0; k < runs.size(); ++k) {
    EXPECT_EQ(runs[k].leaked_at_cut, 0.0) << "leaked before the cut, depth " << depths[k];
  }
  // Measured (1 mm spacing, one thread): 50 Pa, 1.15 kPa, 3.27 kPa; 0, 7.5e-4, 1.55e-3 m^2/s
  // (scripts/bleeding_table.py writes them to docs/vessel_bleeding.csv).
  for (std::size_t k = 1; k < runs.size(); ++k) {
    EXPECT_GT(runs[k].pressure, 1.2 * runs[k - 1].pressure) << "depth " << depths[k];
  }
  EXPECT_GT(runs[1].rate, 0.0);
  EXPECT_GT(runs[1].rate, runs[0].rate + 2e-4);  // at least 4 particles more in the window
  EXPECT_GT(runs[2].rate, 1.5 * runs[1].rate);
}

// The first wall_ruptured event of vessel_section_2d squeezed to t = 0.07 s (type empty: none).
mps::Event first_rupture(double rupture_strain, double& damaged) {
  mps::Scene scene =
      mps::load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_section_2d.yaml",
                      mps::EffectRegistry::builtin(),
                      {"effects[0].rupture_strain=" + std::to_string(rupture_strain)});
  mps::World& w = *scene.world;
  while (w.time < 0.07 - 1e-9) {
    scene.stepper->step();
    for (const auto& e : scene.stepper->events().all()) {
      if (e.type != "wall_ruptured") continue;
      damaged = 0.0;
      for (const double d : w.particles.scalar_field("damage")) damaged += d > 0.0;
      return e;
    }
  }
  return {};
}

TEST(VesselBleeding, WallRupturesUnderTheToolsBeyondItsThreshold) {
  double damaged = 0.0;
  const mps::Event e = first_rupture(0.05, damaged);
  std::printf(
      "rupture_strain 0.05: first wall_ruptured at t = %.4f s, (%.2f, %.2f) mm, %g bonds, "
      "%g particles damaged\n",
      e.time, 1e3 * e.position.x(), 1e3 * e.position.y(), e.value, damaged);
  ASSERT_EQ(e.type, "wall_ruptured");
  EXPECT_GT(e.value, 0.0);
  EXPECT_GT(damaged, 0.0);
  EXPECT_LT(std::abs(e.position.x()), 0.004);  // under the jaw or over the support (|y| > 3 mm)
  EXPECT_GT(std::abs(e.position.y()), 0.003);
  double none = 0.0;
  EXPECT_EQ(first_rupture(0.2, none).type, "") << "a threshold of 0.2 is not reached";
}

}  // namespace
