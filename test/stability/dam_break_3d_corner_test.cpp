// Hard case: the 3D dam break (config/scenes/dam_break_3d.yaml: a 0.25 x 0.15 x 0.5 m column in a
// 1.0 x 0.15 m tank with 0.6 m walls, open at the top), the scene's adaptive step (Courant 0.2),
// at the scene's l0 = 25 mm for its whole second (the front's impact on the far wall at t ~ 0.35 s,
// where the leading floor particles run into the bottom corner, the run-up and the plunge back)
// and at 12.5 mm (9,600 fluid particles) through the impact and the run-up, 0.5 s (its whole
// second takes about seven minutes on two cores, where its first half takes two). No fluid particle
// may pass a wall or a corner:
//  - below the wall top every fluid particle stays within the first wall layers' centres,
//    x in [-l0/2, 1 + l0/2], y in [-l0/2, 0.15 + l0/2], z >= -l0/2 (a particle is a cell of
//    width l0 centred l0/2 inside the wall's face; a particle beyond that has crossed the face);
//  - fluid that goes over the top of the 0.6 m end walls (the run-up reaches about 1.2 m) is
//    physics: it is exempt from the check and may leave the domain, counted;
//  - no particle lost silently: the count plus those counted leaving is the initial count;
//  - no NaN, and speed below 3 sqrt(2 g H) = 9.4 m/s (H = 0.5 m; the scene's own max_speed 10
//    m/s would roll such a step back).
// In 3D the holes of a wall layer are wider than the collision distance: without the scene's
// no_penetration on the tank, at l0 = 12.5 mm a leading floor particle (z = 1.6 mm) passed the far
// wall's bottom corner to x = 1.0072 m at t = 0.338 s. Today both complete with none through.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <set>
#include <sstream>
#include <string>

#include "mps_sim/app/simulation_run.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

constexpr double kTankLength = 1.0, kTankDepth = 0.15, kWallTop = 0.6;  // m (the scene file)
constexpr double kSpeedBound = 9.4;                                     // m/s, 3 sqrt(2 g 0.5 m)

// The first fluid particle outside the tank's walls below their top, or too fast ("" if none).
// Particles above an end wall's top are remembered in `spilled` and exempt from then on.
std::string violation(const World& w, std::set<std::int64_t>& spilled) {
  const auto& p = w.particles;
  const double h = 0.5 * w.spacing;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::Fluid) continue;
    const Vec3& x = p.position[i];
    std::ostringstream why;
    if (!x.allFinite() || !p.velocity[i].allFinite()) {
      why << "fluid particle " << p.id[i] << " is not finite";
      return why.str();
    }
    if (x.z() > kWallTop) spilled.insert(p.id[i]);
    if (spilled.count(p.id[i]) != 0) continue;
    const bool inside = x.x() >= -h && x.x() <= kTankLength + h && x.y() >= -h &&
                        x.y() <= kTankDepth + h && x.z() >= -h;
    if (!inside) {
      why << "fluid particle " << p.id[i] << " went through a wall: (" << x.x() << ", " << x.y()
          << ", " << x.z() << ")";
      return why.str();
    }
    if (p.velocity[i].norm() > kSpeedBound) {
      why << "fluid particle " << p.id[i] << " at " << p.velocity[i].norm() << " m/s";
      return why.str();
    }
  }
  return "";
}

struct Case {
  double spacing, duration;  // m, s
};

class DamBreak3D : public ::testing::TestWithParam<Case> {};

TEST_P(DamBreak3D, NoWaterThroughTheTanksWallsOrCorners) {
  const double spacing = GetParam().spacing;
  Scene scene = load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/dam_break_3d.yaml",
                           EffectRegistry::builtin(), {"spacing=" + std::to_string(spacing)});
  const World& w = *scene.world;
  const std::size_t n0 = w.particles.size();
  std::set<std::int64_t> spilled;
  std::string bad;
  RunOptions options;
  options.duration = GetParam().duration;
  SimulationRun run(scene, options);
  const RunSummary s = run.run([&](const StepReport&) {
    bad = violation(w, spilled);
    if (!bad.empty()) bad = "t = " + std::to_string(w.time) + " s: " + bad;
    return bad.empty();
  });
  std::printf(
      "3D dam break, l0 = %.1f mm: t = %.3f s, %lld steps, %d rollbacks, %zu left the "
      "domain, %zu spilled over the walls\n",
      1e3 * spacing, w.time, static_cast<long long>(s.steps), s.rollbacks, s.particles_left,
      spilled.size());
  EXPECT_TRUE(bad.empty()) << bad;
  EXPECT_TRUE(s.failure.empty()) << s.failure;
  EXPECT_TRUE(s.completed) << "stopped at t = " << w.time;
  EXPECT_EQ(w.particles.size() + s.particles_left, n0) << "particles unaccounted for";
  EXPECT_LE(s.particles_left, spilled.size()) << "particles left without going over a wall";
}

INSTANTIATE_TEST_SUITE_P(Spacings, DamBreak3D,
                         ::testing::Values(Case{0.025, 1.0}, Case{0.0125, 0.5}),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           return info.param.spacing > 0.02 ? std::string("l0_25mm")
                                                            : std::string("l0_12_5mm");
                         });

}  // namespace
}  // namespace mps
