// An effect exists only if the scene lists it: a registered but unlisted effect is never
// constructed and never called, a listed one is constructed once and called once per step, and
// the pipeline holds exactly the listed effects in the registry's rank order.
#include "mps_sim/scene/effect_registry.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "mps_sim/effects/gravity.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

struct SpyCounters {
  int constructed = 0;
  int accelerations = 0;
  int step_ends = 0;
};

class SpyEffect : public Effect {
 public:
  explicit SpyEffect(SpyCounters& c) : c_(c) {}
  std::string name() const override { return "spy"; }
  void add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) override {
    (void)ctx;
    (void)acc;
    ++c_.accelerations;
  }
  void end_step(const EffectContext& ctx, EventLog& events) override {
    (void)ctx;
    (void)events;
    ++c_.step_ends;
  }

 private:
  SpyCounters& c_;
};

EffectRegistry registry_with_spy(SpyCounters& counters) {
  EffectRegistry registry = EffectRegistry::builtin();
  registry.add("spy", 99, [&counters](const ParamReader& params, World& world) {
    (void)world;
    params.expect_keys({"type"});
    ++counters.constructed;
    return std::make_unique<SpyEffect>(counters);
  });
  return registry;
}

std::string scene_with_effects(const std::string& effects) {
  return R"(name: still_water
dimension: 2
spacing: 0.05
time_step: {mode: fixed, dt: 0.001}
materials:
  water: {behaviour: fluid, density: 1000.0}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.3, 0.2]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0], max: [0.3, 0.4], fill: hollow,
     open: [+y]}
effects:
)" + effects;
}

std::vector<std::string> pipeline_names(const Scene& s) {
  std::vector<std::string> names;
  for (const auto& e : s.stepper->pipeline()) names.push_back(e->name());
  return names;
}

constexpr int kSteps = 5;

void step(Scene& s) {
  for (int k = 0; k < kSteps; ++k) ASSERT_EQ(s.stepper->step().rollbacks, 0);
}

TEST(EffectRegistry, BuiltinNamesAndRanks) {
  const EffectRegistry r = EffectRegistry::builtin();
  EXPECT_TRUE(r.contains("gravity"));
  EXPECT_TRUE(r.contains("viscosity"));
  EXPECT_FALSE(r.contains("spy"));
  EXPECT_LT(r.rank("gravity"), r.rank("viscosity"));  // body forces first
}

TEST(EffectRegistry, UnlistedEffectIsNeverConstructedNorCalled) {
  SpyCounters c;
  const EffectRegistry registry = registry_with_spy(c);
  ASSERT_TRUE(registry.contains("spy"));
  Scene s = load_scene_text(scene_with_effects("  - {type: gravity, g: [0.0, -9.81]}\n"),
                            "unlisted.yaml", registry);
  EXPECT_EQ(pipeline_names(s), std::vector<std::string>({"gravity"}));
  step(s);
  EXPECT_EQ(c.constructed, 0);
  EXPECT_EQ(c.accelerations, 0);
  EXPECT_EQ(c.step_ends, 0);
}

// A listed effect switched off (`active: false`, as --set effects[k].active=false does for the
// bubble without surface tension) is not built either; only its key `active` is read.
TEST(EffectRegistry, InactiveEffectIsNeverConstructedNorCalled) {
  SpyCounters c;
  const EffectRegistry registry = registry_with_spy(c);
  Scene s = load_scene_text(
      scene_with_effects("  - {type: spy, active: false}\n  - {type: gravity, g: [0.0, -9.81]}\n"),
      "inactive.yaml", registry);
  EXPECT_EQ(pipeline_names(s), std::vector<std::string>({"gravity"}));
  step(s);
  EXPECT_EQ(c.constructed, 0);
  EXPECT_EQ(c.accelerations + c.step_ends, 0);
  // Switched back on by an override, it is built, and `active` is not an unknown key to it.
  Scene on = load_scene_text(
      scene_with_effects("  - {type: spy, active: false}\n  - {type: gravity, g: [0.0, -9.81]}\n"),
      "inactive.yaml", registry, {"effects[0].active=true"});
  EXPECT_EQ(c.constructed, 1);
  EXPECT_EQ(pipeline_names(on), std::vector<std::string>({"gravity", "spy"}));
}

TEST(EffectRegistry, ListedEffectIsConstructedOnceAndCalledEachStep) {
  SpyCounters c;
  const EffectRegistry registry = registry_with_spy(c);
  // Listed before gravity: the pipeline still runs it after gravity (rank 99 > 10).
  Scene s =
      load_scene_text(scene_with_effects("  - {type: spy}\n  - {type: gravity, g: [0.0, -9.81]}\n"),
                      "listed.yaml", registry);
  EXPECT_EQ(c.constructed, 1);
  EXPECT_EQ(pipeline_names(s), std::vector<std::string>({"gravity", "spy"}));
  EXPECT_NE(dynamic_cast<const SpyEffect*>(s.stepper->pipeline()[1].get()), nullptr);
  step(s);
  EXPECT_EQ(c.constructed, 1);
  EXPECT_EQ(c.accelerations, kSteps);
  EXPECT_EQ(c.step_ends, kSteps);
}

TEST(EffectRegistry, PipelineHoldsExactlyTheListedEffects) {
  SpyCounters c;
  const EffectRegistry registry = registry_with_spy(c);
  {
    Scene s = load_scene_text(scene_with_effects("  - {type: viscosity}\n"), "visc.yaml", registry);
    EXPECT_EQ(pipeline_names(s), std::vector<std::string>({"viscosity"}));  // no implicit gravity
  }
  {
    Scene s = load_scene_text(scene_with_effects("  []\n"), "none.yaml", registry);
    EXPECT_TRUE(s.stepper->pipeline().empty());
  }
  {
    Scene s = load_scene_text(scene_with_effects("  - {type: viscosity}\n  - {type: spy}\n"
                                                 "  - {type: gravity, g: [0.0, -1.0]}\n"),
                              "all.yaml", registry);
    EXPECT_EQ(pipeline_names(s), std::vector<std::string>({"gravity", "viscosity", "spy"}));
    const auto* g = dynamic_cast<const Gravity*>(s.stepper->pipeline()[0].get());
    ASSERT_NE(g, nullptr);
    EXPECT_EQ(g->g(), Vec3(0.0, -1.0, 0.0));
  }
  EXPECT_EQ(c.constructed, 1);
}

TEST(EffectRegistry, EffectListedTwiceIsAnError) {
  SpyCounters c;
  const EffectRegistry registry = registry_with_spy(c);
  EXPECT_THROW(load_scene_text(scene_with_effects("  - {type: spy}\n  - {type: spy}\n"),
                               "twice.yaml", registry),
               SceneError);
}

}  // namespace
}  // namespace mps
