// Hard cases of the vessel, on its 2D cross-section
// config/scenes/vessel_section_2d.yaml (a blood-filled elastic ring between a support and a jaw):
//  - a jab: the jaw hits the ring at 1 m/s;
//  - a crush: the jaw presses the ring flat against the support (the gap closes to 2 l0);
//  - a stiff wall: E = 1 MPa (the top of arterial stiffness), squeezed as in the scene;
//  - a fast release: squeezed, then the jaw pulled away at 1 m/s (the wall springs back and the
//    squeezed blood expands: the wall is in tension).
// Each must keep every particle finite and inside the domain, speeds bounded (a few times the
// tool's speed), no particle lost, and the density error of the blood bounded; when the stepper
// rolls back (halves dt), it says so with a reason.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

const std::string kScene = std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_section_2d.yaml";

struct Outcome {
  double max_speed = 0.0, max_density_error = 0.0, peak_force = 0.0;
  bool finite = true;
  std::size_t particles_before = 0, particles_after = 0;
  int rollbacks = 0;
  bool rollbacks_explained = true;
};

Outcome run(const std::vector<std::string>& sets, double duration) {
  mps::Scene scene = mps::load_scene(kScene, mps::EffectRegistry::builtin(), sets);
  mps::World& w = *scene.world;
  Outcome o;
  o.particles_before = w.particles.size();
  const int jaw = w.tools.find("jaw");
  while (w.time < duration - 1e-9) {
    const mps::StepReport r = scene.stepper->step();
    o.rollbacks += r.rollbacks;
    // Density error over the step (blood only, from the report), after the first contact
    // transient of a few steps.
    if (w.step > 5) o.max_density_error = std::max(o.max_density_error, r.max_density_error);
    o.peak_force = std::max(o.peak_force, w.tools.tool(jaw).wrench.force.norm());
  }
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const auto& p = w.particles;
    o.finite = o.finite && p.position[i].allFinite() && p.velocity[i].allFinite();
    if (p.kind[i] == mps::ParticleKind::Fluid || p.kind[i] == mps::ParticleKind::Solid) {
      o.max_speed = std::max(o.max_speed, p.velocity[i].norm());
    }
  }
  for (const auto& e : scene.stepper->events().all()) {
    if (e.type == "rollback" && e.message.find("rolled back (") == std::string::npos) {
      o.rollbacks_explained = false;
    }
  }
  o.particles_after = w.particles.size();
  std::printf("  speed %.3g m/s, density error %.3g, peak jaw force %.3g N/m, rollbacks %d\n",
              o.max_speed, o.max_density_error, o.peak_force, o.rollbacks);
  return o;
}

void expect_healthy(const Outcome& o, double speed_bound) {
  EXPECT_TRUE(o.finite);
  EXPECT_EQ(o.particles_after, o.particles_before) << "particles lost";
  EXPECT_LT(o.max_speed, speed_bound);
  // The worst density error of the blood over the run. In the plain squeeze it averages 3 % and
  // peaks at 9 % (a few-step transient as the wall moves, measured); the 1 MPa wall peaks at
  // 12 %, a jab or a fast release at 28-29 %. 40 % is the bound: a blow-up goes far beyond it
  // within a step or two.
  EXPECT_LT(o.max_density_error, 0.40);
  EXPECT_TRUE(o.rollbacks_explained);
}

TEST(VesselHardCases, JabAtOneMetrePerSecond) {
  // From 0.5 mm above the wall to 3 mm into it in 3.5 ms (1 m/s), then hold.
  const Outcome o = run({"tools[1].max_speed=2.0",
                         "tools[1].trajectory=[{t: 0.0035, position: [0.0, 0.007]}, "
                         "{t: 0.03, position: [0.0, 0.007]}]"},
                        0.03);
  expect_healthy(o, 5.0);  // five times the jab's speed
  EXPECT_GT(o.peak_force, 1.0);
}

TEST(VesselHardCases, CrushFlatAgainstTheSupport) {
  // The jaw comes down to 2 l0 above the support: the ring (20 mm) is crushed to a 2 mm gap.
  const Outcome o = run({"tools[1].trajectory=[{t: 0.1, position: [0.0, -0.0085]}, "
                         "{t: 0.12, position: [0.0, -0.0085]}]",
                         "bodies[1].active=false"},
                        0.12);
  expect_healthy(o, 2.0);
  EXPECT_GT(o.peak_force, 1.0);
}

TEST(VesselHardCases, StiffWallOneMegapascal) {
  const Outcome o = run({"materials.wall.youngs_modulus=1.0e6"}, 0.06);
  // The fastest particle at the end is a few particles rattling between the stiff wall and the
  // jaw: 1.4-3.5 m/s in runs that differ only by rounding (summation order of the bond and
  // neighbour loops, measured), so the bound is the jab's 5 m/s; a blow-up goes far beyond.
  expect_healthy(o, 5.0);
}

TEST(VesselHardCases, FastReleaseLeavesTheWallInTension) {
  // Squeeze 3 mm in 0.05 s, then pull the jaw away at 1 m/s.
  const Outcome o = run({"tools[1].trajectory=[{t: 0.05, position: [0.0, 0.0075]}, "
                         "{t: 0.06, position: [0.0, 0.0175]}, {t: 0.08, position: [0.0, 0.0175]}]"},
                        0.08);
  expect_healthy(o, 5.0);
}

}  // namespace
