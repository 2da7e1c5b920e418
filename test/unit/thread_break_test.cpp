// The thread-break detector (effects/thread_break.hpp): a strip of fluid between two tools is one
// connected part touching both, so no event; with a gap wider than the interaction radius cut
// through its middle it is two parts, and the detector says so once, with the stretch (the
// change of the tools' separation) as its value. The neck_area probe (sim/probes.cpp) on the same
// strip: its width (4 mm) whole, half that with the top two rows notched out of its middle, 0 cut.
#include <gtest/gtest.h>

#include <string>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

// A 10 x 4 mm strip (l0 = 1 mm) between two 3 mm blocks; the right one moves `move` m to +x
// over 0.1 s.
std::string strip_scene(double move) {
  return R"(
name: strip
dimension: 2
spacing: 0.001
time_step: {mode: fixed, dt: 0.001}
materials:
  polymer: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-3}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: strip, material: polymer, shape: box, min: [-0.005, -0.002], max: [0.005, 0.002]}
tools:
  - {name: left, material: steel, shape: box, min: [-0.003, -0.002], max: [0.0, 0.002],
     pose: {position: [-0.005, 0.0]}}
  - {name: right, material: steel, shape: box, min: [0.0, -0.002], max: [0.003, 0.002],
     pose: {position: [0.005, 0.0]}, trajectory: [{t: 0.1, position: [)" +
         std::to_string(0.005 + move) + R"(, 0.0]}]}
effects:
  - {type: thread_break, material: polymer, tools: [left, right]}
probes:
  - {type: neck_area, name: neck, material: polymer, tools: [left, right]}
)";
}

int breaks(const Stepper& s) {
  int n = 0;
  for (const auto& e : s.events().all()) n += e.type == "thread_broke" ? 1 : 0;
  return n;
}

double neck(Scene& scene) {
  std::vector<double> row;
  scene.probes.at(0)->sample(*scene.world, *scene.stepper, StepReport{}, row);
  return row.at(0);
}

// Removes the fluid with |x| < 1.5 mm (the strip's two middle columns) and, with top_only, y > 0.
void cut_middle(Scene& scene, bool top_only) {
  auto& p = scene.world->particles;
  std::vector<bool> keep(p.size(), true);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool middle = std::abs(p.position[i].x()) < 0.0015;
    keep[i] = !(p.kind[i] == ParticleKind::Fluid && middle && (!top_only || p.position[i].y() > 0));
  }
  p.keep_only(keep);
}

TEST(ThreadBreak, AnIntactStripHolds) {
  Scene scene = load_scene_text(strip_scene(0.0), "strip.yaml", EffectRegistry::builtin());
  for (int k = 0; k < 5; ++k) scene.stepper->step();
  EXPECT_EQ(breaks(*scene.stepper), 0);
}

TEST(ThreadBreak, ACutStripBreaksOnceWithItsStretch) {
  Scene scene = load_scene_text(strip_scene(0.002), "strip.yaml", EffectRegistry::builtin());
  scene.stepper->step();
  ASSERT_EQ(breaks(*scene.stepper), 0);
  cut_middle(scene, false);  // a gap of 3 mm, more than re = 2.1 l0
  for (int k = 0; k < 3; ++k) scene.stepper->step();
  ASSERT_EQ(breaks(*scene.stepper), 1);
  const Event* broke = nullptr;
  for (const auto& e : scene.stepper->events().all()) {
    if (e.type == "thread_broke") broke = &e;
  }
  // Broken after the step at t = 1 ms -> 2 ms: the right tool has moved 2 mm / 0.1 s * 2 ms.
  EXPECT_NEAR(broke->time, 0.002, 1e-12);
  EXPECT_NEAR(broke->value, 0.002 * 0.002 / 0.1, 1e-9);
}

TEST(NeckArea, IsTheStripsWidthThenHalfThenZero) {
  Scene whole = load_scene_text(strip_scene(0.0), "strip.yaml", EffectRegistry::builtin());
  EXPECT_NEAR(neck(whole), 0.004, 1e-12);  // 4 rows: 8 particles of l0^2 in a window of 2 l0
  Scene notched = load_scene_text(strip_scene(0.0), "strip.yaml", EffectRegistry::builtin());
  cut_middle(notched, true);
  EXPECT_NEAR(neck(notched), 0.002, 1e-12);
  Scene cut = load_scene_text(strip_scene(0.0), "strip.yaml", EffectRegistry::builtin());
  cut_middle(cut, false);
  EXPECT_EQ(neck(cut), 0.0);
}

TEST(ThreadBreak, BadParametersAreSceneErrors) {
  std::string text = strip_scene(0.0);
  const std::string good = "tools: [left, right]";
  text.replace(text.find(good), good.size(), "tools: [left, middle]");
  EXPECT_THROW(load_scene_text(text, "strip.yaml", EffectRegistry::builtin()), SceneError);
  std::string probe = strip_scene(0.0);
  const std::string tools = "tools: [left, right]}\n";
  probe.replace(probe.rfind(tools), tools.size(), "tools: [left]}\n");
  EXPECT_THROW(load_scene_text(probe, "strip.yaml", EffectRegistry::builtin()), SceneError);
}

}  // namespace
}  // namespace mps
