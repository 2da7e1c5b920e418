// The no-penetration condition on the vessel's lining (NoPenetration), on the blood-filled ring of
// config/scenes/vessel_cut_2d.yaml at rest (no cut, no jaw motion), with the effect added:
//  - at rest the blood sits about l0 inside the lining, so nothing is moved;
//  - a blood particle put into the wall, half a spacing beyond the lining, is back at least `gap`
//    inside the lining's plane after one step (measured along the lining's outward normal at the
//    lining particle nearest to it, which for the ring is the radial direction), and has no
//    outward velocity left;
//  - where the lining is cut (its bonds broken) the same particle is left where the flow takes it.
// And against a fixed wall's surface, on a small 3D tank of water (l0 = 10 mm) at rest:
//  - the surface normals point into the wall: straight down on the floor's first layer, along the
//    diagonal at the edge where the floor meets an end wall (both by the lattice's symmetry);
//  - at rest nothing is moved;
//  - a water particle put into a hole of the end wall's first layer (between four wall particles,
//    where the collision distance 0.5 l0 does not reach it) on its way out at 1 m/s is back behind
//    the wall's face after one step, with no outward velocity.
#include "mps_sim/effects/no_penetration.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "mps_sim/mps/wall_surface.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

// vessel_cut_2d.yaml with the no-penetration effect, without its cut and its jaw's motion.
Scene ring(const std::vector<std::string>& overrides = {}) {
  std::ifstream in(std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_cut_2d.yaml");
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  const std::string effects = "effects:\n";
  yaml.replace(yaml.find(effects), effects.size(),
               effects + "  - {type: no_penetration, material: blood, wall: wall, gap: 0.5}\n");
  std::vector<std::string> sets = {"effects[1].cuts=[]", "tools[1].trajectory=[]"};
  sets.insert(sets.end(), overrides.begin(), overrides.end());
  return load_scene_text(yaml, std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_cut_2d.yaml",
                         EffectRegistry::builtin(), sets);
}

// The scene's no_penetration effect; a scene without one ends the test (it throws, and gtest
// reports the exception as the test's failure) rather than reading through a null pointer.
const NoPenetration& effect_of(const Scene& s) {
  const auto* e = find_effect<NoPenetration>(s.stepper->pipeline());
  if (e == nullptr) throw std::logic_error("the scene has no no_penetration effect");
  return *e;
}

// The blood particle nearest to the ring's inner surface on the +x axis (the lining there is at
// the inner radius, 7 mm, and its normal points along +x).
Index blood_at_right(const World& w) {
  Index best = -1;
  const Index blood = w.material_index("blood");
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if (w.particles.material[i] != blood) continue;
    const Vec3& x = w.particles.position[i];
    if (best < 0 || x.x() - std::abs(x.y()) >
                        w.particles.position[best].x() - std::abs(w.particles.position[best].y())) {
      best = static_cast<Index>(i);
    }
  }
  return best;
}

// The x of the lining (innermost wall particle) near the +x axis.
double lining_x(const World& w) {
  double x = 1e300;
  const Index wall = w.material_index("wall");
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    const Vec3& p = w.particles.position[i];
    if (w.particles.material[i] == wall && std::abs(p.y()) < 0.6 * w.spacing && p.x() > 0.0) {
      x = std::min(x, p.x());
    }
  }
  return x;
}

TEST(NoPenetration, MovesNothingAtRest) {
  Scene s = ring();
  for (int k = 0; k < 5; ++k) s.stepper->step();
  EXPECT_EQ(effect_of(s).corrections(), 0u);
}

TEST(NoPenetration, BloodInTheWallGoesBackInside) {
  Scene s = ring();
  World& w = *s.world;
  s.stepper->step();
  const Index b = blood_at_right(w);
  ASSERT_GE(b, 0);
  const double lining = lining_x(w);
  w.particles.position[b] = Vec3(lining + 0.5 * w.spacing, 0.0, 0.0);
  w.particles.velocity[b] = Vec3(0.05, 0.0, 0.0);  // on its way out
  s.stepper->step();
  ASSERT_GE(effect_of(s).corrections(), 1u);
  // Back gap = 0.5 l0 inside the lining's plane (the nearest lining particle is within a fraction
  // of l0 of the axis, so its normal is radial to within a few degrees: 0.1 l0 of slack).
  EXPECT_LT(w.particles.position[b].x(), lining - 0.4 * w.spacing);
  EXPECT_LE(w.particles.velocity[b].x(), 1e-9);
}

TEST(NoPenetration, LetsBloodThroughACut) {
  Scene s = ring({"effects[1].cuts=[{t: 0.0, point: [0.0085, 0.0], radius: 0.0025}]"});
  World& w = *s.world;
  s.stepper->step();  // the cut breaks the bonds around the +x axis
  const Index b = blood_at_right(w);
  const double lining = lining_x(w);
  w.particles.position[b] = Vec3(lining + 0.5 * w.spacing, 0.0, 0.0);
  w.particles.velocity[b] = Vec3(0.05, 0.0, 0.0);
  const std::size_t before = effect_of(s).corrections();
  s.stepper->step();
  EXPECT_EQ(effect_of(s).corrections(), before) << "the cut lining held the blood in";
  EXPECT_GT(w.particles.position[b].x(), lining);
}

// Water 0.1 x 0.1 x 0.05 m in a 0.1 m tank (open at the top), l0 = 10 mm, held by no_penetration.
Scene tank() {
  const std::string yaml = R"(
name: tank_3d
dimension: 3
spacing: 0.01
duration: 0.01
time_step: {mode: fixed, dt: 0.001}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  tank: {behaviour: fixed_wall}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0, 0.0], max: [0.1, 0.1, 0.05]}
  - {name: tank, material: tank, shape: box, min: [0.0, 0.0, 0.0], max: [0.1, 0.1, 0.1],
     fill: hollow, open: [+z]}
effects:
  - {type: gravity, g: [0.0, 0.0, -9.81]}
  - {type: no_penetration, material: water, wall: tank}
)";
  return load_scene_text(yaml, "tank_3d.yaml", EffectRegistry::builtin());
}

// The particle nearest to x.
Index nearest_to(const World& w, const Vec3& x) {
  Index best = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if ((w.particles.position[i] - x).squaredNorm() <
        (w.particles.position[best] - x).squaredNorm()) {
      best = static_cast<Index>(i);
    }
  }
  return best;
}

TEST(NoPenetration, FixedWallSurfaceNormalsPointIntoTheWall) {
  Scene s = tank();
  const World& w = *s.world;
  const auto& normal = w.particles.vector_field(kWallSurfaceNormal);
  const Index floor = nearest_to(w, Vec3(0.045, 0.045, -0.005));
  EXPECT_LT((normal[floor] - Vec3(0.0, 0.0, -1.0)).norm(), 1e-9) << normal[floor].transpose();
  const Index edge = nearest_to(w, Vec3(0.105, 0.045, -0.005));
  EXPECT_LT((normal[edge] - Vec3(1.0, 0.0, -1.0).normalized()).norm(), 1e-9)
      << normal[edge].transpose();
  const Index second_layer = nearest_to(w, Vec3(0.045, 0.045, -0.015));
  EXPECT_EQ(normal[second_layer], Vec3::Zero());
}

TEST(NoPenetration, FixedWallMovesNothingAtRest) {
  Scene s = tank();
  for (int k = 0; k < 5; ++k) s.stepper->step();
  EXPECT_EQ(effect_of(s).corrections(), 0u);
}

TEST(NoPenetration, WaterInAHoleOfTheWallGoesBackInside) {
  Scene s = tank();
  World& w = *s.world;
  s.stepper->step();
  // The end wall's first layer is at x = 0.105 m, its particles at y, z = 0.005 + k l0: (0.1, 0.03)
  // is the centre of a hole, 0.71 l0 from the four around it.
  const Index b = nearest_to(w, Vec3(0.095, 0.025, 0.025));
  ASSERT_EQ(w.particles.kind[b], ParticleKind::Fluid);
  w.particles.position[b] = Vec3(0.106, 0.03, 0.03);
  w.particles.velocity[b] = Vec3(1.0, 0.0, 0.0);
  s.stepper->step();
  ASSERT_GE(effect_of(s).corrections(), 1u);
  EXPECT_LE(w.particles.position[b].x(), 0.1 + 1e-9) << "not behind the wall's face";
  EXPECT_LE(w.particles.velocity[b].x(), 1e-9);
}

}  // namespace
}  // namespace mps
