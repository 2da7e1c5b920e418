// Tool contact (Contact, Eq. 43 in penalty form) on an elastic block, without fluid or gravity:
//  - out of contact the tool's wrench is exactly zero;
//  - in contact, Newton's third law: the force on the tool equals minus the force on the bodies
//    it touches. The bodies' force is measured independently, as the change of the block's
//    momentum over the step divided by dt (the block's internal elastic forces conserve momentum,
//    so only the tool's push changes it).
#include <gtest/gtest.h>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

const char* kScene = R"(
name: contact
dimension: 2
spacing: 0.002
time_step: {mode: fixed, dt: 1.0e-4}
materials:
  gel: {behaviour: elastic_solid, density: 1000.0, youngs_modulus: 1.0e5, poisson_ratio: 0.3}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: block, material: gel, shape: box, min: [0.0, 0.0], max: [0.04, 0.02]}
tools:
  - name: probe
    material: steel
    shape: box
    min: [-0.005, 0.0]
    max: [0.005, 0.01]
    pose: {position: [0.02, 0.03]}
    trajectory:
      - {t: 0.04, position: [0.02, 0.016]}
effects:
  - {type: elasticity}
  - {type: contact}
domain: {min: [-0.05, -0.05], max: [0.1, 0.1]}
)";

mps::Vec3 block_momentum(const mps::World& w) {
  mps::Vec3 p = mps::Vec3::Zero();
  const double volume = w.spacing * w.spacing;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if (w.particles.kind[i] != mps::ParticleKind::Solid) continue;
    p += w.materials[w.particles.material[i]].density * volume * w.particles.velocity[i];
  }
  return p;
}

TEST(Contact, ZeroOutOfContactAndNewtonsThirdLawInContact) {
  mps::Scene scene = mps::load_scene_text(kScene, "contact", mps::EffectRegistry::builtin(), {});
  mps::World& w = *scene.world;
  const int probe = w.tools.find("probe");
  int out_of_contact = 0, in_contact = 0;
  double largest = 0.0;
  while (w.time < 0.04 - 1e-9) {
    const mps::Vec3 before = block_momentum(w);
    const mps::StepReport r = scene.stepper->step();
    const mps::Vec3 on_bodies = (block_momentum(w) - before) / r.dt;
    const mps::Vec3 on_tool =
        w.tools.tool(probe).pose.orientation * w.tools.tool(probe).wrench.force;
    // The probe's lowest particles sit l0/2 above its frame origin, the block's top ones l0/2
    // below y = 0.02: they are in reach (closer than l0) only once the origin is below 0.02.
    if (w.tools.tool(probe).pose.position.y() > 0.0205) {
      EXPECT_EQ(on_tool.norm(), 0.0) << "t=" << w.time;
      ++out_of_contact;
    } else if (on_tool.norm() > 0.0) {
      EXPECT_NEAR((on_tool + on_bodies).norm(), 0.0, 1e-9 * on_tool.norm()) << "t=" << w.time;
      EXPECT_GT(on_tool.y(), 0.0) << "the block pushes the probe up";
      largest = std::max(largest, on_tool.norm());
      ++in_contact;
    }
  }
  EXPECT_GT(out_of_contact, 50);
  EXPECT_GT(in_contact, 50);
  // The push is of the order of the block's stiffness times the indentation (E * 4 mm per metre
  // of depth is 400 N/m): a spring that hardly acted, or one that exploded, fails here.
  EXPECT_GT(largest, 10.0);
  EXPECT_LT(largest, 1.0e4);
}

}  // namespace
