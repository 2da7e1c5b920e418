// Rupture and bleeding on config/scenes/vessel_cut_2d.yaml: the blood-filled elastic
// ring on its support, squeezed by the jaw to a depth and held, cut through its side at t = 0.05 s
// during the hold.
//  - "Blood inside an intact, pressurised vessel never leaks": at the deepest squeeze, without the
//    cut, no blood particle leaks (leaked_volume stays 0, no bleeding event) over the whole run.
//  - "A cut in a pressurised vessel bleeds more the higher the inside pressure": at three squeeze
//    depths (1, 2.5 and 4 mm) the blood's mean pressure before the cut grows, and the blood that
//    leaks in the 50 ms after the cut, averaged over three cut times (45, 50 and 55 ms), is
//    larger at the pressurised depths.
//    Why not the first 20 ms after one cut: the jet through a fresh breach is chaotic; a change of
//    floating-point summation order alone (neighbour lists in another order) moved that leak from
//    15 / 31 particles to 80 / 40 at 2.5 / 4 mm. Over 50 ms the leak has nearly stopped (the
//    pressure falls as the squeezed lumen empties), so it measures the volume the squeeze drives
//    out, which grows with the squeeze, rather than one realisation of the jet; three cut times
//    average three realisations. Asserted: each pressurised squeeze (2.5 and 4 mm, 1.2-3.1 kPa)
//    leaks at least 10 particles more than the nearly unpressurised 1 mm one (about 50 Pa; a
//    breach flow grows like sqrt(p), so 5-8 times faster). Between 2.5 and 4 mm sqrt(p) expects
//    only 1.3 times the leak, and one cut's count spreads from 2 to 40 particles between
//    realisations (other summation orders, max_dt 0.49 ms instead of 0.5: 3-cut means 26-39 at
//    4 mm, 26-30 at 2.5 mm), so three cuts cannot order those two; their pressures are ordered.
//  - A cut wall that blows up is reported as such, not as a leak. Nothing in this scene moves as
//    fast as the wall's elastic wave speed c = sqrt(E / rho) = 13.5 m/s: the jet leaves at about
//    Bernoulli's sqrt(2 p / rho) (2.4 m/s at 3.1 kPa) and the cut wall snaps back at its strain
//    times c; measured 0.65-4.1 m/s after the cut. With max_dt 0.49 ms, 3 of the 9 cut runs blew
//    up (elastic particles thrown out of the domain at tens of m/s, all 156 blood particles then
//    counted as leaked): the wall's instability after a cut, which this bound reports.
//  - The wall ruptures where it is strained beyond rupture_strain: squeezing vessel_section_2d
//    with rupture_strain 0.05 breaks bonds (wall_ruptured) under the tools, where the ring bends
//    most, while 0.2 breaks none over the same squeeze.
// The independent answers are the physics' direction (pressure drives the flow out of the breach;
// no breach, no way out) and the particle count itself (each leaked particle is l0^2 of blood).
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/effects/bleeding.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

const std::string kScene = std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_cut_2d.yaml";
constexpr double kWindow = 0.05;
const double kWallWaveSpeed = std::sqrt(2.0e5 / 1100.0);  // m/s, sqrt(E / rho) of the wall
const double kCutTimes[] = {0.045, 0.05, 0.055};

struct Bleed {
  double pressure = 0.0;       // mean blood pressure over the 10 ms before the cut (the hold)
  double leaked_at_cut = 0.0;  // m^2 at the cut
  double leaked = 0.0;         // m^2 over [cut, cut + window]
  double leaked_at_end = 0.0;  // m^2 at the end of the run
  int bleeding_events = 0;
  double max_speed = 0.0;  // m/s, the fastest particle after the cut
};

// The section squeezed `depth` in 0.04 s and held; cut at `cut` (none if cut <= 0; the pressure is
// then averaged over [0.04, 0.05) s) and run until `until`.
Bleed squeeze(double depth, double cut, double until) {
  const double jaw = 0.0105 - depth;  // the jaw's frame starts 0.5 mm above the ring
  std::vector<std::string> sets = {"tools[1].trajectory=[{t: 0.04, position: [0.0, " +
                                   std::to_string(jaw) + "]}, {t: 0.2, position: [0.0, " +
                                   std::to_string(jaw) + "]}]"};
  sets.push_back(cut > 0.0 ? "effects[0].cuts=[{t: " + std::to_string(cut) +
                                 ", point: [0.0085, 0.0], radius: 0.0025}]"
                           : "effects[0].cuts=[]");
  mps::Scene scene = mps::load_scene(kScene, mps::EffectRegistry::builtin(), sets);
  mps::World& w = *scene.world;
  const mps::Bleeding* bleeding = mps::Bleeding::of(scene.stepper->pipeline());
  EXPECT_NE(bleeding, nullptr);
  const double before = cut > 0.0 ? cut : 0.05;
  Bleed r;
  int samples = 0;
  bool at_cut = false, at_window = false;
  while (w.time < until - 1e-9) {
    const mps::StepReport report = scene.stepper->step();
    if (cut > 0.0 && w.time > cut) r.max_speed = std::max(r.max_speed, report.max_speed);
    if (w.time >= before - 0.01 && w.time < before) {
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
    if (cut > 0.0 && !at_cut && w.time >= cut) {
      at_cut = true;
      r.leaked_at_cut = bleeding->leaked_volume();
    }
    if (cut > 0.0 && !at_window && w.time >= cut + kWindow) {
      at_window = true;
      r.leaked = bleeding->leaked_volume() - r.leaked_at_cut;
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
  const Bleed r = squeeze(0.004, 0.0, 0.1);
  std::printf("intact, 4 mm squeeze: blood pressure %.4g Pa, leaked %.3g m^2, %d bleeding events\n",
              r.pressure, r.leaked_at_end, r.bleeding_events);
  EXPECT_GT(r.pressure, 1000.0);  // pressurised (measured 2.9 kPa)
  EXPECT_EQ(r.leaked_at_end, 0.0);
  EXPECT_EQ(r.bleeding_events, 0);
}

TEST(VesselBleeding, CutBleedsMoreAtHigherPressure) {
  const double depths[] = {0.001, 0.0025, 0.004};
  const double l0_2 = 1e-6;  // m^2, one particle's area (l0 = 1 mm)
  std::vector<Bleed> mean;
  for (const double d : depths) {
    Bleed m;
    std::string each;
    for (const double cut : kCutTimes) {
      const Bleed r = squeeze(d, cut, cut + kWindow);
      EXPECT_EQ(r.leaked_at_cut, 0.0) << "leaked before the cut, depth " << d << ", cut " << cut;
      EXPECT_LT(r.max_speed, kWallWaveSpeed)
          << "the cut wall blew up (depth " << d << ", cut at " << cut << " s)";
      m.pressure += r.pressure / 3;
      m.leaked += r.leaked / 3;
      each += (each.empty() ? "" : ", ") + std::to_string(std::lround(r.leaked / l0_2));
    }
    std::printf(
        "cut, %.1f mm squeeze: blood pressure %.4g Pa, leak rate %.3g m^2/s (%.1f particles "
        "in %.0f ms; cuts at 45, 50, 55 ms: %s)\n",
        1e3 * d, m.pressure, m.leaked / kWindow, m.leaked / l0_2, 1e3 * kWindow, each.c_str());
    mean.push_back(m);
  }
  // Written to docs/vessel_bleeding.csv by scripts/bleeding_table.py.
  for (std::size_t k = 1; k < mean.size(); ++k) {
    EXPECT_GT(mean[k].pressure, 1.2 * mean[k - 1].pressure) << "depth " << depths[k];
  }
  EXPECT_GT(mean[1].leaked, mean[0].leaked + 10 * l0_2) << "2.5 mm against 1 mm";
  EXPECT_GT(mean[2].leaked, mean[0].leaked + 10 * l0_2) << "4 mm against 1 mm";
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
