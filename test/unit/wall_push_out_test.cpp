// collision.wall_push_out: a fluid particle at rest closer than the collision distance (0.5 l0)
// to a wall particle is moved out to that distance in the step; without the key the collision,
// which treats approaching pairs only, leaves it where it is. The particle is alone above a
// floor, and the pressure equation's source is switched off (relaxation 1e-12): the pair's
// number density would otherwise give the wall particle a pressure that repels the fluid
// particle by itself (with the default clamp and minimum-pressure gradient; in tension, as on
// the spinnability pulls, it attracts it instead). So only the collision moves it.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

constexpr double kL0 = 0.001;

const char* const kFloor = R"(name: push_out
dimension: 2
spacing: 0.001
time_step: {mode: fixed, dt: 1.0e-6}
pressure: {relaxation: 1.0e-12}
materials:
  water: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-6}
  floor: {behaviour: fixed_wall}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.003, 0.003]}
  - {name: floor, material: floor, shape: box, min: [-0.005, -0.004], max: [0.008, 0.0],
     fill: block, layers: 2, dummy_layers: 2}
)";

double nearest_wall_distance(const Particles& p, Index i) {
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.kind[j] == ParticleKind::Wall) {
      nearest = std::min(nearest, (p.position[j] - p.position[i]).norm());
    }
  }
  return nearest;
}

// One fluid particle put 0.3 l0 above the floor's top particle nearest x = 1.5 mm, at rest; the
// distance to the nearest wall particle after one step.
double distance_after_a_step(bool push_out) {
  Scene s =
      load_scene_text(kFloor, "push_out.yaml", EffectRegistry::builtin(),
                      {std::string("collision.wall_push_out=") + (push_out ? "true" : "false")});
  Particles& p = s.world->particles;
  Index top = -1;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.kind[j] != ParticleKind::Wall) continue;
    if (top < 0 || p.position[j].y() > p.position[top].y() + 1e-9 ||
        (std::abs(p.position[j].y() - p.position[top].y()) < 1e-9 &&
         std::abs(p.position[j].x() - 0.0015) < std::abs(p.position[top].x() - 0.0015))) {
      top = static_cast<Index>(j);
    }
  }
  std::vector<bool> keep(p.size());
  bool kept_one = false;
  for (std::size_t j = 0; j < p.size(); ++j) {
    const bool fluid = p.kind[j] == ParticleKind::Fluid;
    keep[j] = !fluid || !kept_one;
    if (fluid && !kept_one) {
      kept_one = true;
      p.position[j] = p.position[top] + Vec3(0.0, 0.3 * kL0, 0.0);
      p.velocity[j].setZero();
    }
  }
  p.keep_only(keep);
  Index fluid = -1;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.kind[j] == ParticleKind::Fluid) fluid = static_cast<Index>(j);
  }
  EXPECT_GE(fluid, 0);
  EXPECT_NEAR(nearest_wall_distance(p, fluid), 0.3 * kL0, 1e-12);
  s.stepper->step();
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (p.kind[j] == ParticleKind::Fluid) fluid = static_cast<Index>(j);  // reordering
  }
  return nearest_wall_distance(p, fluid);
}

TEST(WallPushOut, MovesAFluidParticleAtRestOutToTheCollisionDistance) {
  EXPECT_NEAR(distance_after_a_step(true), 0.5 * kL0, 0.01 * kL0);
}

TEST(WallPushOut, WithoutItTheParticleAtRestStaysInside) {
  EXPECT_NEAR(distance_after_a_step(false), 0.3 * kL0, 0.01 * kL0);
}

}  // namespace
}  // namespace mps
