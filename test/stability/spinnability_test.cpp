// The spinnability scene (config/scenes/spinnability.yaml, section 5 of the chapter) at a coarse
// spacing (l0 = 1.4 mm, 1,000 fluid particles), pulled apart at 0.1 m/s: the block must neck
// (the middle of the thread thinner than half the block before it breaks), break exactly once
// (one thread_broke event, with a stretch between 1 and 50 mm), and afterwards lie in two parts,
// each attached to its grip (holding a third of the fluid at least); every particle finite, no
// particle lost, speeds bounded (the grips move at 0.05 m/s; the recoil after the break stays
// below 1 m/s).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <string>
#include <vector>

#include "mps_sim/core/tool_set.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

constexpr double kSpacing = 0.0014;
constexpr double kHalfWidth = 0.007;  // the block: a 14 mm cube

// Radius (largest distance from the x axis) of the fluid in the slab |x| < 0.75 l0, the middle
// of the thread; 0 when the slab is empty.
double neck_radius(const mps::World& w) {
  const auto& p = w.particles;
  double r = 0.0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != mps::ParticleKind::Fluid) continue;
    const mps::Vec3& x = p.position[i];
    if (std::abs(x.x()) < 0.75 * kSpacing) r = std::max(r, std::hypot(x.y(), x.z()));
  }
  return r;
}

// The fluid's connected parts (two particles connected closer than re of the number density):
// for each tool, the share of the fluid in parts that have a particle within 3 l0 of it.
std::vector<double> attached_share(const mps::World& w, int tools) {
  const auto& p = w.particles;
  const auto& tool = p.scalar_field(mps::ToolSet::kToolIndex);
  std::vector<std::size_t> fluid, parent;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == mps::ParticleKind::Fluid) fluid.push_back(i);
  }
  parent.resize(fluid.size());
  std::iota(parent.begin(), parent.end(), 0);
  const auto root = [&](std::size_t a) {
    while (parent[a] != a) a = parent[a] = parent[parent[a]];
    return a;
  };
  const double link2 = w.re_number_density() * w.re_number_density();
  for (std::size_t a = 0; a < fluid.size(); ++a) {
    for (std::size_t b = a + 1; b < fluid.size(); ++b) {
      if ((p.position[fluid[a]] - p.position[fluid[b]]).squaredNorm() < link2) {
        parent[root(a)] = root(b);
      }
    }
  }
  const double reach2 = 9.0 * kSpacing * kSpacing;
  std::vector<std::vector<char>> touches(tools, std::vector<char>(fluid.size(), 0));
  for (std::size_t a = 0; a < fluid.size(); ++a) {
    for (std::size_t j = 0; j < p.size(); ++j) {
      if (p.kind[j] == mps::ParticleKind::Fluid || tool[j] < 0) continue;
      if ((p.position[fluid[a]] - p.position[j]).squaredNorm() < reach2) {
        touches[static_cast<int>(tool[j])][root(a)] = 1;
      }
    }
  }
  std::vector<double> share(tools, 0.0);
  for (std::size_t a = 0; a < fluid.size(); ++a) {
    for (int k = 0; k < tools; ++k) share[k] += touches[k][root(a)];
  }
  for (auto& s : share) s /= static_cast<double>(fluid.size());
  return share;
}

TEST(Spinnability, ThreadNecksBreaksOnceAndBothHalvesStayOnTheirGrips) {
  mps::Scene scene =
      mps::load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/spinnability.yaml",
                      mps::EffectRegistry::builtin(), {"spacing=" + std::to_string(kSpacing)});
  mps::World& w = *scene.world;
  const std::size_t before = w.particles.size();
  const double initial_neck = neck_radius(w);
  double thinnest = initial_neck;  // the neck's least radius before the break (slab not empty)
  double break_time = -1.0, max_speed = 0.0;
  int steps = 0;
  while (w.time < 0.5 && steps < 20000) {
    const mps::StepReport r = scene.stepper->step();
    ++steps;
    max_speed = std::max(max_speed, r.max_speed);
    const auto& events = scene.stepper->events().all();
    if (break_time < 0.0) {
      for (const auto& e : events) {
        if (e.type == "thread_broke") break_time = e.time;
      }
    }
    if (break_time < 0.0) {
      const double r_neck = neck_radius(w);
      if (r_neck > 0.0) thinnest = std::min(thinnest, r_neck);
    } else if (w.time > break_time + 0.025) {
      break;
    }
  }
  int breaks = 0;
  double stretch = 0.0;
  for (const auto& e : scene.stepper->events().all()) {
    if (e.type == "thread_broke") ++breaks, stretch = e.value;
  }
  const auto share = attached_share(w, 2);
  std::printf(
      "%d steps to t = %.3f s; broke at t = %.4f s, stretch %.2f mm; neck radius %.2f -> %.2f mm;"
      " fluid on the grips %.2f / %.2f; max speed %.3f m/s\n",
      steps, w.time, break_time, 1e3 * stretch, 1e3 * initial_neck, 1e3 * thinnest, share[0],
      share[1], max_speed);
  ASSERT_EQ(breaks, 1) << "the thread must break exactly once";
  EXPECT_GT(stretch, 1e-3);
  EXPECT_LT(stretch, 0.05);
  EXPECT_LT(thinnest, 0.5 * kHalfWidth) << "the thread did not neck before it broke";
  EXPECT_GT(share[0], 1.0 / 3.0);
  EXPECT_GT(share[1], 1.0 / 3.0);
  EXPECT_LE(share[0] + share[1], 1.0 + 1e-12) << "one part still holds both grips";
  EXPECT_LT(max_speed, 1.0);
  EXPECT_EQ(w.particles.size(), before) << "particles were lost";
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    EXPECT_TRUE(w.particles.position[i].allFinite() && w.particles.velocity[i].allFinite())
        << "particle " << i;
    if (HasFailure()) break;
  }
}

}  // namespace
