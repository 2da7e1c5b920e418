// The bleeding detector's definition of outside (Bleeding: the winding number of the wall's
// lining), on config/scenes/vessel_cut_2d.yaml without its cut and without the jaw's motion:
//  - at rest every blood particle is inside (winding number within 10 % of 1) and none leaked;
//  - a blood particle put outside the ring (a stand-in for one that left it) is counted as
//    leaked at the next step, once: bleeding_start at its position, rate and cumulative volume
//    l0^2 (one particle), the leaked_volume total l0^2; the others stay inside;
//  - after stop_after with no new leak, bleeding_stop follows with the same total.
#include "mps_sim/effects/bleeding.hpp"

#include <gtest/gtest.h>

#include <string>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

TEST(Bleeding, BloodOutsideTheLiningLeaksOnceWithEvents) {
  Scene scene =
      load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_cut_2d.yaml",
                 EffectRegistry::builtin(), {"effects[0].cuts=[]", "tools[1].trajectory=[]"});
  World& w = *scene.world;
  const Bleeding* bleeding = Bleeding::of(scene.stepper->pipeline());
  ASSERT_NE(bleeding, nullptr);
  scene.stepper->step();
  const auto& winding = w.particles.scalar_field(Bleeding::kWinding);
  const Index blood = w.material_index("blood");
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if (w.particles.material[i] != blood) continue;
    EXPECT_NEAR(winding[i], 1.0, 0.1) << "particle " << i;
  }
  EXPECT_EQ(bleeding->leaked_particles(), 0u);

  // One blood particle 4 mm outside the ring's right side (at rest: it stays there).
  Index moved = -1;
  for (std::size_t i = 0; i < w.particles.size() && moved < 0; ++i) {
    if (w.particles.material[i] == blood) moved = static_cast<Index>(i);
  }
  const Vec3 outside(0.014, 0.0, 0.0);
  w.particles.position[moved] = outside;
  w.particles.velocity[moved].setZero();
  scene.stepper->step();
  const double l0_2 = w.spacing * w.spacing;
  EXPECT_EQ(bleeding->leaked_particles(), 1u);
  EXPECT_DOUBLE_EQ(bleeding->leaked_volume(), l0_2);
  const auto& events = scene.stepper->events().all();
  ASSERT_FALSE(events.empty());
  const Event start = events.back();
  EXPECT_EQ(start.type, "bleeding_start");
  EXPECT_NEAR((start.position - outside).norm(), 0.0, 0.5 * w.spacing);
  EXPECT_DOUBLE_EQ(start.total, l0_2);
  EXPECT_DOUBLE_EQ(start.value, l0_2 / 0.005);  // one particle over report_interval
  for (int k = 0; k < 60 && w.time < 0.03; ++k) scene.stepper->step();
  EXPECT_EQ(bleeding->leaked_particles(), 1u) << "the others are still inside";
  int stops = 0;
  for (const auto& e : scene.stepper->events().all()) {
    if (e.type != "bleeding_stop") continue;
    ++stops;
    EXPECT_DOUBLE_EQ(e.total, l0_2);
    EXPECT_EQ(e.value, 0.0);
  }
  EXPECT_EQ(stops, 1);
}

}  // namespace
}  // namespace mps
