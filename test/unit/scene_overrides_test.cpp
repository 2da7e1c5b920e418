// --set overrides ("dotted.key=value", the value in YAML syntax) are applied to the scene before
// it is read: top-level, nested and list-index keys take effect, a missing block is created, and
// an overridden value is validated like one written in the file.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "mps_sim/effects/gravity.hpp"
#include "mps_sim/mps/reference_density.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

const char* const kTank = R"(name: tank
dimension: 2
spacing: 0.025
time_step: {mode: fixed, dt: 0.001}
pressure: {solver: cg, tolerance: 1.0e-8}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.5, 0.5]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0], max: [0.5, 0.7], fill: hollow,
     open: [+y]}
effects:
  - {type: gravity, g: [0.0, -9.81]}
  - {type: viscosity}
)";

Scene load(const std::vector<std::string>& overrides) {
  return load_scene_text(kTank, "tank.yaml", EffectRegistry::builtin(), overrides);
}

const Gravity& gravity_of(const Scene& s) {
  const auto* g = dynamic_cast<const Gravity*>(s.stepper->pipeline().at(0).get());
  EXPECT_NE(g, nullptr);
  return *g;
}

TEST(SceneOverrides, NoneKeepsTheFile) {
  const Scene s = load({});
  EXPECT_DOUBLE_EQ(s.world->spacing, 0.025);
  EXPECT_EQ(s.world->count(ParticleKind::Fluid), 20u * 20u);  // 0.5 / 0.025 per axis
  EXPECT_EQ(s.stepper->settings().pressure.solver, PressureSettings::Solver::Cg);
  EXPECT_EQ(gravity_of(s).g(), Vec3(0.0, -9.81, 0.0));
}

TEST(SceneOverrides, TopLevelSpacing) {
  const Scene s = load({"spacing=0.05"});
  EXPECT_DOUBLE_EQ(s.world->spacing, 0.05);
  EXPECT_EQ(s.world->count(ParticleKind::Fluid), 10u * 10u);  // the lattice follows
  // n0 and lambda are those of the new spacing.
  const ReferenceDensity ref = reference_density(2, 0.05, s.world->radii);
  EXPECT_DOUBLE_EQ(s.world->reference.lambda, ref.lambda);
}

TEST(SceneOverrides, NestedKey) {
  const Scene s = load({"pressure.solver=cholmod"});
  EXPECT_EQ(s.stepper->settings().pressure.solver, PressureSettings::Solver::Cholmod);
  EXPECT_DOUBLE_EQ(s.stepper->settings().pressure.tolerance, 1e-8);  // its siblings stay
}

TEST(SceneOverrides, ListIndex) {
  const Scene s = load({"effects[0].g=[0,-1]"});
  EXPECT_EQ(gravity_of(s).g(), Vec3(0.0, -1.0, 0.0));
  EXPECT_EQ(s.stepper->pipeline().size(), 2u);  // the list keeps its other items
}

TEST(SceneOverrides, SeveralAtOnceAndMissingBlockIsCreated) {
  const Scene s = load({"spacing=0.05", "pressure.solver=cholmod", "effects[0].g=[0,-1]",
                        "collision.enabled=false", "materials.water.density=1050"});
  EXPECT_DOUBLE_EQ(s.world->spacing, 0.05);
  EXPECT_EQ(s.stepper->settings().pressure.solver, PressureSettings::Solver::Cholmod);
  EXPECT_EQ(gravity_of(s).g(), Vec3(0.0, -1.0, 0.0));
  EXPECT_FALSE(s.stepper->settings().collision.enabled);
  EXPECT_DOUBLE_EQ(s.world->materials.at(s.world->material_index("water")).density, 1050.0);
}

TEST(SceneOverrides, LaterOverrideWins) {
  const Scene s = load({"spacing=0.1", "spacing=0.05"});
  EXPECT_DOUBLE_EQ(s.world->spacing, 0.05);
}

// key=~ removes the key: the loader then takes its default (the scene's name: the file name).
TEST(SceneOverrides, NullRemovesTheKey) {
  EXPECT_EQ(load({}).name, "tank");
  EXPECT_EQ(load({"name=~"}).name, "tank.yaml");
}

TEST(SceneOverrides, OverriddenValuesAreValidated) {
  EXPECT_THROW(load({"spacing=-1"}), SceneError);
  EXPECT_THROW(load({"pressure.solver=magic"}), SceneError);
  EXPECT_THROW(load({"effects[0].g=[0,-1,0]"}), SceneError);  // 3 numbers in 2D
  EXPECT_THROW(load({"spacingg=0.05"}), SceneError);          // an unknown key stays unknown
}

TEST(SceneOverrides, MalformedOverridesAreSceneErrors) {
  // Found by the fuzzer (scripts/fuzz.sh): a name where a list needs an item number, and a key
  // below a plain value, used to escape as std::invalid_argument and YAML::Exception.
  for (const char* bad : {"spacing", "=0.05", "effects[7].g=[0,-1]", "spacing=[0.05",
                          "effects.gravity=1", "spacing.x=1", "bodies[x].min=[0, 0]"}) {
    try {
      load({bad});
      ADD_FAILURE() << "accepted --set " << bad;
    } catch (const SceneError& e) {
      const std::string msg = e.what();
      EXPECT_EQ(msg.rfind("tank.yaml:", 0), 0u) << msg;
      EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
    }
  }
}

}  // namespace
}  // namespace mps
