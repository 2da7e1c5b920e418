// Hard case of bleeding: a cut at the highest inside pressure. The blood-filled
// ring of config/scenes/vessel_cut_2d.yaml is squeezed 5 mm (deeper than the validation's 4 mm)
// in 0.04 s and held. A first run without the cut finds when the blood's mean pressure peaks (the
// squeeze drives it, the hold lets it relax); the second run cuts the wall at that moment. The
// cut run must stay healthy: every particle finite, the blood's speed bounded, every particle
// accounted for (still simulated, or removed when it left the domain, with an event), the breach
// bleeding (a bleeding_start event, leaked volume > 0), and rollbacks explained. Measured: the
// mean pressure peaks at 6.0 kPa at t = 0.047 s, in the hold; the cut run leaks 69 of 156 blood
// particles' area, 38 particles leave the domain, one rollback (1.8 s). It runs with both
// integrators of the wall (the implicit one at fluid steps of up to 2 ms).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/effects/bleeding.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace {

const std::string kScene = std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_cut_2d.yaml";
constexpr double kJaw = 0.0105 - 0.005;  // the jaw's frame starts 0.5 mm above the ring
constexpr double kEnd = 0.1;

std::vector<std::string> squeeze(const std::string& cuts, const std::string& integrator) {
  const std::string jaw = std::to_string(kJaw);
  std::vector<std::string> sets = {"tools[1].trajectory=[{t: 0.04, position: [0.0, " + jaw +
                                       "]}, {t: 0.1, position: [0.0, " + jaw + "]}]",
                                   "effects[0].cuts=" + cuts};
  if (integrator == "implicit") {
    sets.push_back("effects[0].integrator=implicit");
    sets.push_back("time_step.max_dt=0.002");
  }
  return sets;
}

double mean_blood_pressure(const mps::World& w) {
  double p = 0.0;
  int n = 0;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if (w.particles.kind[i] != mps::ParticleKind::Fluid) continue;
    p += w.particles.pressure[i];
    ++n;
  }
  return n > 0 ? p / n : 0.0;
}

// The time of the highest mean blood pressure of the intact squeeze, averaged over 2 ms windows
// (the pressure of one step is noisy: contact and wall waves).
double peak_pressure_time(double& peak, const std::string& integrator) {
  mps::Scene scene =
      mps::load_scene(kScene, mps::EffectRegistry::builtin(), squeeze("[]", integrator));
  mps::World& w = *scene.world;
  constexpr double kWindow = 0.002;
  double sum = 0.0, window_start = 0.0, best_time = 0.0;
  int n = 0;
  peak = 0.0;
  while (w.time < 0.06 - 1e-9) {
    scene.stepper->step();
    sum += mean_blood_pressure(w);
    ++n;
    if (w.time - window_start < kWindow) continue;
    if (sum / n > peak) {
      peak = sum / n;
      best_time = 0.5 * (window_start + w.time);
    }
    sum = 0.0;
    n = 0;
    window_start = w.time;
  }
  return best_time;
}

class CutAtPeakPressure : public testing::TestWithParam<std::string> {};

TEST_P(CutAtPeakPressure, BleedsAndAccountsForEveryParticle) {
  double peak = 0.0;
  const double t_cut = peak_pressure_time(peak, GetParam());
  std::printf("intact 5 mm squeeze: mean blood pressure peaks at %.4g Pa at t = %.4f s\n", peak,
              t_cut);
  EXPECT_GT(peak, 1000.0) << "the squeeze did not pressurise the blood";

  char cut[128];
  std::snprintf(cut, sizeof cut, "[{t: %.5f, point: [0.0085, 0.0], radius: 0.0025}]", t_cut);
  mps::Scene scene =
      mps::load_scene(kScene, mps::EffectRegistry::builtin(), squeeze(cut, GetParam()));
  mps::World& w = *scene.world;
  const mps::Bleeding* bleeding = mps::Bleeding::of(scene.stepper->pipeline());
  ASSERT_NE(bleeding, nullptr);
  const std::size_t before = w.particles.size();
  std::size_t left = 0;
  double max_speed = 0.0, pressure_at_cut = 0.0;
  bool finite = true, at_cut = false;
  int rollbacks = 0, steps = 0;
  while (w.time < kEnd - 1e-9 && steps < 20000) {
    const mps::StepReport r = scene.stepper->step();
    ++steps;
    left += r.particles_left;
    rollbacks += r.rollbacks;
    if (!at_cut && w.time >= t_cut) {
      at_cut = true;
      pressure_at_cut = mean_blood_pressure(w);
    }
    for (std::size_t i = 0; i < w.particles.size(); ++i) {
      finite = finite && w.particles.position[i].allFinite() && w.particles.velocity[i].allFinite();
      if (w.particles.kind[i] == mps::ParticleKind::Fluid) {
        max_speed = std::max(max_speed, w.particles.velocity[i].norm());
      }
    }
    if (!finite) break;
  }
  std::size_t left_events = 0, cuts = 0, starts = 0;
  bool rollbacks_explained = true;
  for (const auto& e : scene.stepper->events().all()) {
    if (e.type == "particles_left_domain") left_events += static_cast<std::size_t>(e.value);
    cuts += e.type == "wall_cut";
    starts += e.type == "bleeding_start";
    if (e.type == "rollback" && e.message.find("rolled back (") == std::string::npos) {
      rollbacks_explained = false;
    }
  }
  std::printf(
      "cut at %.4f s (mean pressure there %.4g Pa): %d steps, leaked %.3g m^2, max blood speed "
      "%.3g m/s, %zu particles left the domain, %d rollbacks\n",
      t_cut, pressure_at_cut, steps, bleeding->leaked_volume(), max_speed, left, rollbacks);
  EXPECT_TRUE(finite);
  EXPECT_GE(w.time, kEnd - 1e-9) << "did not reach the end";
  EXPECT_EQ(cuts, 1u);
  EXPECT_GE(starts, 1u) << "the breach did not bleed";
  EXPECT_GT(bleeding->leaked_volume(), 0.0);
  EXPECT_EQ(w.particles.size() + left, before) << "particles lost";
  EXPECT_EQ(left_events, left);
  // A jet driven by the peak pressure p leaves at about sqrt(2 p / rho) (Bernoulli: 3.4 m/s at the
  // measured 6 kPa; the fastest blood measured 3.6 m/s); 10 m/s bounds it with the spread of the
  // pressure, a blow-up goes far beyond.
  EXPECT_LT(max_speed, 10.0);
  EXPECT_TRUE(rollbacks_explained);
}

INSTANTIATE_TEST_SUITE_P(Integrators, CutAtPeakPressure, testing::Values("explicit", "implicit"),
                         [](const testing::TestParamInfo<std::string>& i) { return i.param; });

}  // namespace
