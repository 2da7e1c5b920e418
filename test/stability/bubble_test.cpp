// The 2D bubble scene (config/scenes/bubble_2d.yaml, section 4 of the chapter, Fig. 5 and 6):
// with surface tension the bubble rises whole and round, lifts a water screen, bursts through
// it and its air leaves; without it (the effect switched off) the air breaks away from the
// bubble before it reaches the surface. Either way no NaN, bounded velocities, and no air
// particle lost before the burst: every air particle is in the water or was released by it.
// These are the chapter's qualitative results (it gives no numbers); the thresholds leave a
// margin around the measured run: with surface tension the rise is >= 0.10 m/s, the aspect
// ratio <= 1.52, 60 of 60 air particles in the bubble at 0.10 s and the largest speed 0.55 m/s;
// without it 24-44 of 60 are left in the bubble by 0.15 s (runs that differ only by rounding, the
// summation order of the neighbour loops: the break-up is chaotic; with surface tension 57-60
// stay), and air particles, 1/10 of the water's
// density, are flung at up to 5.4 m/s (bounded at 10 m/s: a blow-up grows without bound).
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/effects/bubble_watch.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

struct BubbleRun {
  double first_event_time(const std::string& type) const {
    for (const auto& e : events) {
      if (e.type == type) return e.time;
    }
    return std::nan("");
  }
  std::vector<Event> events;
  double max_speed = 0.0;
  double min_rise_until_screen = 1e9;    // mean air velocity up, 0.03 s to the screen
  double max_aspect_until_screen = 0.0;  // after the first 0.02 s
  std::size_t bubble_air_at_010 = 0;
  std::size_t bubble_air_at_015 = 0;
  std::size_t released_before_burst = 0;
  std::size_t left_domain = 0;         // particles lost over the tank's walls
  std::size_t air_total_mismatch = 0;  // |air in the scene + released - initial|, max over steps
  std::size_t min_bubble_air = 0;      // the fewest air particles in the bubble, over the run
  double end_height = 0.0;             // the air's mean height at the end (m)
};

// sqrt of the largest over the smallest eigenvalue of the air's position covariance (d x d).
double aspect_ratio(const Particles& p, Index air, int d, const Vec3& mean) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(d, d);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.material[i] != air) continue;
    const Eigen::VectorXd x = (p.position[i] - mean).head(d);
    c += x * x.transpose();
  }
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(c).eigenvalues();
  return std::sqrt(ev[d - 1] / ev[0]);
}

// Runs config/scenes/<scene>.yaml (up is +y in 2D, +z in 3D) for `duration` seconds.
BubbleRun run(const std::vector<std::string>& overrides, double duration,
              const std::string& scene_name = "bubble_2d") {
  Scene scene = load_scene(std::string(MPS_SOURCE_DIR) + "/config/scenes/" + scene_name + ".yaml",
                           EffectRegistry::builtin(), overrides);
  World& w = *scene.world;
  const int d = w.dimension();
  const auto& watch = dynamic_cast<const BubbleWatch&>(*scene.stepper->pipeline().back());
  const Index air = w.material_index("air");
  std::size_t initial = 0, released = 0;
  for (const auto m : w.particles.material) initial += m == air;
  BubbleRun r;
  r.min_bubble_air = initial;
  while (w.time < duration) {
    const StepReport report = scene.stepper->step();
    released += report.particles_released;
    r.left_domain += report.particles_left;
    if (!watch.burst()) r.released_before_burst += report.particles_released;
    const auto& p = w.particles;
    std::size_t in = 0;
    Vec3 v = Vec3::Zero(), mean = Vec3::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
      EXPECT_TRUE(p.position[i].allFinite() && p.velocity[i].allFinite()) << "t=" << w.time;
      if (p.kind[i] == ParticleKind::Fluid)
        r.max_speed = std::max(r.max_speed, p.velocity[i].norm());
      if (p.material[i] != air) continue;
      ++in;
      v += p.velocity[i];
      mean += p.position[i];
    }
    const long mismatch = static_cast<long>(in + released) - static_cast<long>(initial);
    r.air_total_mismatch = std::max<std::size_t>(r.air_total_mismatch, std::labs(mismatch));
    if (in > 0) r.end_height = mean[d - 1] / static_cast<double>(in);
    if (!watch.screen_formed() && in > 0) {
      mean /= static_cast<double>(in);
      if (w.time > 0.02) {
        r.max_aspect_until_screen =
            std::max(r.max_aspect_until_screen, aspect_ratio(p, air, d, mean));
      }
      if (w.time > 0.03) r.min_rise_until_screen = std::min(r.min_rise_until_screen, v[d - 1] / in);
    }
    if (w.time <= 0.10) r.bubble_air_at_010 = watch.bubble_air();
    if (w.time <= 0.15) r.bubble_air_at_015 = watch.bubble_air();
    r.min_bubble_air = std::min(r.min_bubble_air, watch.bubble_air());
  }
  r.events = scene.stepper->events().all();
  return r;
}

TEST(Bubble, WithSurfaceTensionRisesWholeThenBurstsAndDisappears) {
  const BubbleRun r = run({}, 0.25);
  const double screen = r.first_event_time("screen_formed");
  const double burst = r.first_event_time("bubble_burst");
  const double gone = r.first_event_time("bubble_gone");
  std::printf(
      "screen %.3f s, burst %.3f s, gone %.3f s; slowest rise %.3f m/s, largest aspect "
      "%.2f, bubble air at 0.10 s %zu, max speed %.2f m/s\n",
      screen, burst, gone, r.min_rise_until_screen, r.max_aspect_until_screen, r.bubble_air_at_010,
      r.max_speed);
  ASSERT_TRUE(std::isfinite(screen) && std::isfinite(burst) && std::isfinite(gone));
  EXPECT_LE(screen, burst);
  EXPECT_LE(burst, gone);
  EXPECT_GT(screen, 0.10) << "the bubble needs time to rise 27 mm";
  EXPECT_GT(r.min_rise_until_screen, 0.05);
  EXPECT_LT(r.max_aspect_until_screen, 1.6) << "surface tension keeps the bubble round";
  EXPECT_GE(r.bubble_air_at_010, 57u) << "the bubble stays whole while it rises";
  EXPECT_EQ(r.released_before_burst, 0u);
  EXPECT_EQ(r.air_total_mismatch, 0u) << "every air particle is in the water or released";
  EXPECT_EQ(r.left_domain, 0u);
  EXPECT_LT(r.max_speed, 5.0);
}

TEST(Bubble, WithoutSurfaceTensionTheAirBreaksAwayBeforeTheSurface) {
  const BubbleRun r = run({"effects[2].active=false"}, 0.2);
  std::printf("bubble air at 0.15 s %zu of 60, screen %.3f s, burst %.3f s, max speed %.2f m/s\n",
              r.bubble_air_at_015, r.first_event_time("screen_formed"),
              r.first_event_time("bubble_burst"), r.max_speed);
  EXPECT_LT(r.bubble_air_at_015, 54u) << "at least a tenth of the air broke away";
  EXPECT_EQ(r.released_before_burst, 0u);
  EXPECT_EQ(r.air_total_mismatch, 0u);
  EXPECT_LT(r.max_speed, 10.0);
}

// Hard cases: surface tension three times water's (the capillary step shrinks by sqrt(3); the
// stepper rolls back 15 times and recovers), and a bubble that starts touching the side wall.
// Measured: both burst (at 0.189 and 0.209 s) with no particle lost; the strong screen's burst
// throws spray at up to 9.3 m/s (bounded at 20 m/s here: a blow-up runs into the stepper's
// 1000 m/s guard within a few steps). 5x water's loses 3 particles over the tank wall and 10x
// throws 206 out (a known limit, not tested).
TEST(Bubble, HardCasesStrongSurfaceTensionAndWallContactStayStable) {
  for (const auto& overrides : std::vector<std::vector<std::string>>{
           {"effects[2].coefficient=0.216"}, {"bodies[0].center=[0.0045, 0.0075]"}}) {
    const BubbleRun r = run(overrides, 0.25);
    std::printf("%s: burst %.3f s, max speed %.2f m/s\n", overrides[0].c_str(),
                r.first_event_time("bubble_burst"), r.max_speed);
    EXPECT_TRUE(std::isfinite(r.first_event_time("bubble_burst"))) << overrides[0];
    EXPECT_EQ(r.released_before_burst, 0u) << overrides[0];
    EXPECT_EQ(r.air_total_mismatch, 0u) << overrides[0];
    EXPECT_EQ(r.left_domain, 0u) << overrides[0];
    EXPECT_LT(r.max_speed, 20.0) << overrides[0];
  }
}

// The real density ratio, water to air 1000:1 (air 1.2 kg/m^3), with the multiphase options of
// docs/surface-tension.md: the pair-density pressure force (pressure.multiphase_gradient:
// pairwise), a relaxation time of the density error (pressure.relaxation_time: 0.01 s) and a
// collision distance of 0.7 l0 between air particles (collision.light_distance). With none of them
// (the defaults) the first steps blow up; with the pair density but the fixed relaxation 0.2 the
// run blows up at 0.025 s; without the air's collision distance it runs but the bubble breaks up
// (11-51 of 60 air particles in it at 0.10 s, depending on dt). Measured here: screen at
// 0.162 s, burst at 0.183 s, gone at 0.186 s, 59 of 60 in the bubble at 0.10 s, 1.6 m/s at
// most (six variants of dt, tau and surface tension: burst at 0.161-0.183 s, 52-60 of 60); the
// build of aaa4f4f: screen 0.160 s, burst 0.172 s, gone 0.176 s, 55 of 60, 1.7 m/s.
// Asserted: no NaN, bounded speeds, no particle lost over the tank's walls, no air lost but
// at the burst, the bubble stays whole while it rises, reaches the surface and bursts.
TEST(Bubble, HardCaseRealAirDensityRatio1000StaysStableAndBursts) {
  const BubbleRun r = run({"materials.air.density=1.2", "pressure.multiphase_gradient=pairwise",
                           "pressure.relaxation_time=0.01", "collision.light_distance=0.7"},
                          0.25);
  const double burst = r.first_event_time("bubble_burst");
  std::printf(
      "1000:1: screen %.3f s, burst %.3f s, gone %.3f s; slowest rise %.3f m/s, bubble air at "
      "0.10 s %zu, max speed %.2f m/s, lost %zu\n",
      r.first_event_time("screen_formed"), burst, r.first_event_time("bubble_gone"),
      r.min_rise_until_screen, r.bubble_air_at_010, r.max_speed, r.left_domain);
  EXPECT_TRUE(std::isfinite(burst)) << "the bubble reaches the surface and bursts";
  EXPECT_GT(burst, 0.10) << "the bubble needs time to rise 27 mm";
  EXPECT_GE(r.bubble_air_at_010, 45u) << "the bubble stays whole while it rises";
  EXPECT_EQ(r.released_before_burst, 0u);
  EXPECT_EQ(r.air_total_mismatch, 0u) << "every air particle is in the water or released";
  EXPECT_EQ(r.left_domain, 0u);
  EXPECT_LT(r.max_speed, 10.0);
}

// The 3D bubble (bubble_3d.yaml: 160 air particles, radius 3.5 l0) at 1000:1, with the options
// of the 2D case but an air-air collision distance of 0.9 l0 instead of 0.7. With 0.7 the air
// inside the bubble (smoothed density near air's own: a fifth of the 3D bubble's air, half of
// the 2D one's) is squeezed, its closest pair to 0.28 l0 (0.9: 0.58 l0), while the weakly relaxed
// pressure of the whole tank swings between 0 and 600 Pa in the first 15 ms, and then flies
// apart at 4-5 m/s (docs/surface-tension.md): the
// bubble sheds air (139 of 160 left at 0.03 s) and shed air reaches the surface at 0.031 s, an
// early burst (at l0 = 0.7 mm too: 495 of 503 left, burst at 0.028 s; not resolution). With 0.8
// the burst comes at 0.047 s. With 0.9 the bubble stays whole: measured with mps_run, 155-160 of
// 160 in it until the burst at 0.084 s (screen 0.069 s; the shipped 10:1 scene: 0.111 s), none
// lost; five variants (tau 0.005 and 0.02, max_dt 2.5e-4, courant 0.1, light distance 1.0) burst
// at 0.074-0.088 s with 147-160 of 160 in the bubble and none lost. This window (to 0.06 s, 57 s
// on one thread) keeps the test short, since 0.7's shedding shows by 0.03 s. The count of air
// left in the bubble at 0.06 s is sensitive to rounding: changes that leave every operator the
// same up to summation order (neighbour lists with the short-radius pairs first) gave 145 of 160
// instead of 159, at the same height (16.2 mm) and top speed (2.1 m/s), with no shed air at the
// surface. The failure this case guards against is the early burst of shed air (0.7: at
// 0.031 s), which the burst check catches; the count is bounded at 130 (at most 30 shed, twice
// the spread seen), none lost, the bubble rises, speeds bounded (5 m/s: 0.7's fliers reached
// 4.8).
TEST(Bubble, HardCase3dRealAirDensityRatio1000RisesWhole) {
  const BubbleRun r = run({"materials.air.density=1.2", "pressure.multiphase_gradient=pairwise",
                           "pressure.relaxation_time=0.01", "collision.light_distance=0.9"},
                          0.06, "bubble_3d");
  std::printf(
      "3D 1000:1 to 0.06 s: fewest in the bubble %zu of 160, height %.1f mm, max speed "
      "%.2f m/s, burst %.3f s, lost %zu\n",
      r.min_bubble_air, 1e3 * r.end_height, r.max_speed, r.first_event_time("bubble_burst"),
      r.left_domain);
  EXPECT_TRUE(std::isnan(r.first_event_time("bubble_burst"))) << "no shed air at the surface";
  EXPECT_GE(r.min_bubble_air, 130u) << "the bubble stays whole while it rises";
  EXPECT_EQ(r.released_before_burst, 0u);
  EXPECT_EQ(r.air_total_mismatch, 0u) << "every air particle is in the water or released";
  EXPECT_EQ(r.left_domain, 0u);
  EXPECT_GT(r.end_height, 0.012) << "the bubble rises (from 6 mm)";
  EXPECT_LT(r.max_speed, 5.0);
}

}  // namespace
}  // namespace mps
