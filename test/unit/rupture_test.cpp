// Rupture of elastic bonds (Elasticity: rupture_strain, cuts), on a small elastic block without
// fluid, by calling the effect's sub-step directly:
//  - a bond stretched beyond rupture_strain breaks and carries no force any more: a particle
//    pulled far out of the block has a large restoring acceleration without rupture and exactly
//    none with it (all its bonds broke), and its damage is 1;
//  - a cut breaks exactly the bonds that pass within its radius of its point (counted here from
//    the particle positions alone), a second identical cut breaks none (bonds never heal), and each
//    particle's damage is its share of broken bonds;
//  - a timed scene cut fires at its time and emits wall_cut with the count.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "mps_sim/app/session.hpp"
#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

std::string block_scene(const std::string& elasticity_keys) {
  return R"(
name: rupture
dimension: 2
spacing: 0.001
time_step: {mode: fixed, dt: 1.0e-5}
materials:
  gel: {behaviour: elastic_solid, density: 1000.0, youngs_modulus: 1.0e5, poisson_ratio: 0.3}
bodies:
  - {name: block, material: gel, shape: box, min: [0.0, 0.0], max: [0.012, 0.008]}
effects:
  - {type: elasticity)" +
         elasticity_keys + R"(}
domain: {min: [-0.02, -0.02], max: [0.04, 0.04]}
)";
}

Elasticity& elasticity_of(Scene& s) {
  for (const auto& e : s.stepper->pipeline()) {
    if (auto* el = dynamic_cast<Elasticity*>(e.get())) return *el;
  }
  throw std::runtime_error("no elasticity");
}

// One solid sub-step's acceleration from the elasticity effect (neighbours built here).
std::vector<Vec3> solid_acceleration(Scene& s, NeighborSearch& neighbors) {
  World& w = *s.world;
  neighbors.build(w.particles.position, w.domain, 1.001 * w.re_gradient());
  std::vector<Vec3> acc(w.particles.size(), Vec3::Zero());
  const SolidContext ctx{w, neighbors, 1e-6, 1e-6, 0, 1};
  elasticity_of(s).add_solid_acceleration(ctx, acc);
  return acc;
}

// The particle nearest to x.
Index nearest(const World& w, const Vec3& x) {
  Index best = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if ((w.particles.position[i] - x).norm() < (w.particles.position[best] - x).norm()) {
      best = static_cast<Index>(i);
    }
  }
  return best;
}

TEST(Rupture, OverstretchedBondsBreakAndCarryNoForce) {
  for (const bool rupture : {false, true}) {
    SCOPED_TRACE(rupture ? "rupture_strain 0.5" : "no rupture");
    Scene s = load_scene_text(block_scene(rupture ? ", rupture_strain: 0.5" : ""), "rupture",
                              EffectRegistry::builtin(), {});
    World& w = *s.world;
    NeighborSearch neighbors;
    solid_acceleration(s, neighbors);  // builds the reference bonds at rest
    const Index corner = nearest(w, Vec3(0.0115, 0.0075, 0.0));
    // Pulled 4 mm out (every bond of the corner at least doubles: stretch > 0.5).
    w.particles.position[corner] += Vec3(0.004, 0.0, 0.0);
    const std::vector<Vec3> acc = solid_acceleration(s, neighbors);
    const double damage = w.particles.scalar_field(Elasticity::kDamage)[corner];
    if (rupture) {
      EXPECT_GT(elasticity_of(s).broken_bonds(), 0u);
      EXPECT_EQ(acc[corner].norm(), 0.0);
      EXPECT_DOUBLE_EQ(damage, 1.0);
    } else {
      EXPECT_EQ(elasticity_of(s).broken_bonds(), 0u);
      EXPECT_LT(acc[corner].x(), -1e3);  // pulled back hard
      EXPECT_EQ(damage, 0.0);
    }
    // The other particles: a bond breaks only when stretched beyond the threshold, so every
    // particle whose bonds are all at rest length keeps damage 0.
    const auto& dmg = w.particles.scalar_field(Elasticity::kDamage);
    const double re = w.re_gradient();
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      if (static_cast<Index>(i) == corner) continue;
      const bool bonded_to_corner =
          (w.particles.position[i] - (w.particles.position[corner] - Vec3(0.004, 0, 0))).norm() <
          re;
      if (!bonded_to_corner) {
        EXPECT_EQ(dmg[i], 0.0) << "particle " << i;
      } else if (rupture) {
        EXPECT_GT(dmg[i], 0.0) << "particle " << i;
      }
    }
  }
}

TEST(Rupture, CutBreaksExactlyTheBondsWithinItsRadiusAndDamageIsTheirShare) {
  Scene s = load_scene_text(block_scene(""), "rupture", EffectRegistry::builtin(), {});
  World& w = *s.world;
  const Vec3 point(0.00613, 0.0017, 0.0);  // off the lattice: no bond at exactly the radius
  const double radius = 0.00231;
  // Independent count: bonds are the pairs of solid particles closer than re (w(r) > 0).
  const auto& x = w.particles.position;
  const double re = w.re_gradient();
  const std::size_t n = w.particles.size();
  std::vector<int> bonds(n, 0), broken(n, 0);
  int expected = 0;
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if ((x[j] - x[i]).norm() >= re) continue;
      ++bonds[i], ++bonds[j];
      // Distance from the point to the segment x_i-x_j, by sampling it finely (independent of
      // the closed form the effect uses; a bond within 1e-6 m of the radius would be ambiguous).
      double nearest = 1e300;
      for (int k = 0; k <= 20000; ++k) {
        nearest = std::min(nearest, (x[i] + (k / 20000.0) * (x[j] - x[i]) - point).norm());
      }
      ASSERT_GT(std::abs(nearest - radius), 1e-6)
          << x[i].transpose() << " / " << x[j].transpose() << " " << nearest;
      if (nearest <= radius) {
        ++expected, ++broken[i], ++broken[j];
      }
    }
  }
  ASSERT_GT(expected, 10);
  Elasticity& el = elasticity_of(s);
  EXPECT_EQ(el.cut(w, point, radius), expected);  // before any step: bonds built on demand
  EXPECT_EQ(el.broken_bonds(), static_cast<std::size_t>(expected));
  EXPECT_EQ(el.cut(w, point, radius), 0);  // never heal, never break twice
  NeighborSearch neighbors;
  solid_acceleration(s, neighbors);  // writes the output fields
  const auto& damage = w.particles.scalar_field(Elasticity::kDamage);
  int damaged = 0;
  for (std::size_t i = 0; i < n; ++i) {
    EXPECT_NEAR(damage[i], static_cast<double>(broken[i]) / bonds[i], 1e-12) << "particle " << i;
    damaged += damage[i] > 0.0;
  }
  EXPECT_GT(damaged, 0);
  EXPECT_THROW(el.cut(w, Vec3(std::nan(""), 0.0, 0.0), radius), std::invalid_argument);
  EXPECT_THROW(el.cut(w, point, 0.0), std::invalid_argument);
  EXPECT_THROW(el.cut(w, point, -1.0), std::invalid_argument);
}

TEST(Rupture, TimedCutFiresAtItsTimeWithAnEvent) {
  Scene s =
      load_scene_text(block_scene(", cuts: [{t: 5.0e-5, point: [0.006, 0.004], radius: 0.0015}]"),
                      "rupture", EffectRegistry::builtin(), {});
  World& w = *s.world;
  while (w.time < 4e-5) s.stepper->step();
  EXPECT_EQ(elasticity_of(s).broken_bonds(), 0u);
  while (w.time < 8e-5) s.stepper->step();
  const std::size_t broken = elasticity_of(s).broken_bonds();
  EXPECT_GT(broken, 10u);
  int cuts = 0;
  for (const auto& e : s.stepper->events().all()) {
    if (e.type != "wall_cut") continue;
    ++cuts;
    EXPECT_EQ(e.value, static_cast<double>(broken));
    EXPECT_NEAR(e.position.x(), 0.006, 1e-12);
  }
  EXPECT_EQ(cuts, 1);
}

TEST(Rupture, SessionCutLogsAnEventAndRefusesBadRequests) {
  const std::string file = testing::TempDir() + "rupture_block.yaml";
  std::ofstream(file) << block_scene("");
  Session session(file, LoadOptions{});
  const int broken = session.cut(Vec3(0.006, 0.004, 0.0), 0.0015);
  EXPECT_GT(broken, 10);
  const auto& events = session.stepper().events().all();
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.back().type, "wall_cut");
  EXPECT_EQ(events.back().value, static_cast<double>(broken));
  const std::size_t logged = events.size();
  EXPECT_THROW(session.cut(Vec3(0.006, std::nan(""), 0.0), 0.0015), std::invalid_argument);
  EXPECT_THROW(session.cut(Vec3(0.006, 0.004, 0.0), 0.0), std::invalid_argument);
  EXPECT_EQ(session.stepper().events().all().size(), logged);  // nothing logged
  // The cut vessel goes on stepping.
  EXPECT_EQ(session.advance_to(1e-4, 100).reached, true);
  EXPECT_TRUE(session.failure().empty()) << session.failure();
  // A scene without elastic solids has nothing to cut.
  const std::string fluid = testing::TempDir() + "rupture_fluid.yaml";
  std::ofstream(fluid) << R"(
name: fluid
dimension: 2
spacing: 0.01
time_step: {mode: fixed, dt: 1.0e-3}
materials:
  water: {behaviour: fluid, density: 1000.0}
bodies:
  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.1, 0.1]}
domain: {min: [-0.1, -0.1], max: [0.2, 0.2]}
)";
  Session water(fluid, LoadOptions{});
  EXPECT_THROW(water.cut(Vec3(0.05, 0.05, 0.0), 0.01), std::runtime_error);
  std::remove(file.c_str());
  std::remove(fluid.c_str());
}

}  // namespace
}  // namespace mps
