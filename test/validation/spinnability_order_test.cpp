// The spinnability scene's model ordering where docs/viscoelasticity.md claims it: pulled apart
// at 0.068 m/s at Table 1's spacing (l0 = 1.4 mm, 1,000 fluid particles), a Larson thread
// (zeta 0.01) stretches farther before it breaks than a Giesekus one (alpha 0.5), as in the
// chapter's Table 1 (21.4 against 2.3 mm there). The set-up is the one
// scripts/spinnability_table.py uses for that cell (the grips part at the speed, the stretch is the
// thread_broke event's value); this loop steps the scene itself, and seed 0 gives Giesekus 30.87 mm
// as in the table and Larson 34.33 mm, inside the table's range for it. A thread breaks where its
// particles let it, so one run is one sample of a spread: over the jitter seeds 0-2 the docs' table
// has Giesekus at 29.7-30.9 mm and Larson at 32.9-36.9 mm, ranges that do not overlap, so each
// seed's pair must keep the order. At 0.1 m/s the ranges overlap (seed 0: 33.7 against 33.8 mm) and
// at the two fast pulls the models break alike: the check belongs to this speed and spacing. The
// default run compares seed 0 (a few minutes of one core); the label `long` runs seeds 0-2
// (spinnability_order_seeds).
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

constexpr double kSpeed = 0.068;      // m/s, the grips' parting speed
constexpr double kGripX0 = 0.00705;   // the grips' frames at t = 0 (spinnability.yaml)
constexpr double kMaxStretch = 0.05;  // m, as the script pulls: no break by then is a failure

// The stretch at break (m) of the scene with `model` and jitter `seed`; -1 if it did not break.
double stretch_at_break(const std::string& model, int seed) {
  const double duration = kMaxStretch / kSpeed;
  const std::string x_end = std::to_string(kGripX0 + 0.5 * kSpeed * duration);
  std::vector<std::string> sets = {"spacing=0.0014",
                                   "effects[1].model=" + model,
                                   "tools[0].trajectory[0].t=" + std::to_string(duration),
                                   "tools[0].trajectory[0].position=[-" + x_end + ", 0.0, 0.0]",
                                   "tools[1].trajectory[0].t=" + std::to_string(duration),
                                   "tools[1].trajectory[0].position=[" + x_end + ", 0.0, 0.0]"};
  // A model takes only its own keys (the script's MODEL_SETS): the scene's Giesekus alpha goes,
  // Larson's zeta and G = mu0 / lambda = 20 Pa come.
  if (model == "larson") {
    sets.insert(sets.end(),
                {"effects[1].alpha=~", "effects[1].zeta=0.01", "effects[1].modulus=20.0"});
  }
  if (seed > 0) sets.push_back("bodies[0].jitter_seed=" + std::to_string(seed));
  mps::Scene scene =
      mps::load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/spinnability.yaml",
                      mps::EffectRegistry::builtin(), sets);
  const mps::World& w = *scene.world;
  while (w.time < duration - 1e-9) {
    scene.stepper->step();
    for (const auto& e : scene.stepper->events().all()) {
      if (e.type == "thread_broke") return e.value;
    }
  }
  return -1.0;
}

int seeds() {
  const char* n = std::getenv("MPS_SPINNABILITY_SEEDS");
  return n ? std::max(1, std::atoi(n)) : 1;
}

TEST(SpinnabilityOrder, LarsonStretchesFartherThanGiesekusAt68MillimetresPerSecond) {
  for (int seed = 0; seed < seeds(); ++seed) {
    const double giesekus = stretch_at_break("giesekus", seed);
    const double larson = stretch_at_break("larson", seed);
    std::printf("seed %d, 0.068 m/s: stretch at break Giesekus %.2f mm, Larson %.2f mm\n", seed,
                1e3 * giesekus, 1e3 * larson);
    ASSERT_GT(giesekus, 0.0) << "the Giesekus thread did not break by a stretch of 50 mm";
    ASSERT_GT(larson, 0.0) << "the Larson thread did not break by a stretch of 50 mm";
    EXPECT_GT(larson, giesekus) << "seed " << seed;
  }
}

}  // namespace
