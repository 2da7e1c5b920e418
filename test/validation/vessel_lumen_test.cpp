// Blood inside an intact vessel stays in its lumen, judged by the bleeding detector's winding
// number w of the wall's lining (field winding_number; effects/bleeding.hpp), and the clamps of an
// open tube close the lumen when the detector lists them in closed_by.
//
// What w should be, independently of the engine: the lining is a row of point sources s_i
// (spacing s, about l0). Seen from a point at distance d on the lumen side of a straight stretch of
// it, the stretch's sources, summed as s d / (2 pi (d^2 + k^2 s^2)) over k, give (1/2) coth(pi d/s)
// when the point faces a source and (1/2) tanh(pi d/s) when it faces a gap (a continuous line:
// 1/2); the rest of the closed lining gives the other 1/2. So w >= 1/2 + (1/2) tanh(pi d / s),
// which tends to 1/2 only as d -> 0 (a plane of sources in 3D behaves alike).
//  - Blood at its rest distance from the wall, d ~ l0 = s: w >= 1/2 + tanh(pi)/2 = 0.998 from the
//    geometry, less the detector's calibration spread (w0 is the mean over the blood at the start;
//    measured 0.967-1.027 at rest in the 2D section): w >= 0.9 holds with margin.
//  - w < 0.9 means a blood particle pressed within 0.35 s of the lining (tanh(pi d / s) < 0.8),
//    i.e. into the wall's first layer; w < 1/2 means it is past the lining: through the wall.
// The detector counts a particle as leaked below 0.25.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <string>
#include <vector>

#include "mps_sim/effects/bleeding.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps {
namespace {

struct Lumen {
  double min_w = 1e300, max_w = -1e300, t_min = 0.0;
  std::size_t leaked = 0;
  bool completed = false;
};

// Steps the scene to `until`, tracking the blood's winding numbers after every step.
Lumen track(Scene& scene, double until) {
  World& w = *scene.world;
  const Index blood = w.material_index("blood");
  Lumen l;
  try {
    while (w.time < until - 1e-9) {
      scene.stepper->step();
      const auto& winding = w.particles.scalar_field(Bleeding::kWinding);
      for (std::size_t i = 0; i < w.particles.size(); ++i) {
        if (w.particles.material[i] != blood) continue;
        if (winding[i] < l.min_w) l.min_w = winding[i], l.t_min = w.time;
        l.max_w = std::max(l.max_w, winding[i]);
      }
    }
    l.completed = true;
  } catch (const SimulationFailure& e) {
    ADD_FAILURE() << e.what();
  }
  l.leaked = Bleeding::of(scene.stepper->pipeline())->leaked_particles();
  return l;
}

// The 2D section with the bleeding detector and no cut (config/scenes/vessel_cut_2d.yaml), the
// jaw (frame 0.5 mm above the ring) squeezing `depth` in 0.1 s and holding to 0.12 s.
Lumen squeeze_section(double depth) {
  const std::string jaw = std::to_string(0.0105 - depth);
  Scene scene = load_scene(
      std::string(MPS_SOURCE_DIR) + "/config/scenes/vessel_cut_2d.yaml", EffectRegistry::builtin(),
      {"effects[0].cuts=[]", "tools[1].trajectory=[{t: 0.1, position: [0.0, " + jaw +
                                 "]}, {t: 0.12, position: [0.0, " + jaw + "]}]"});
  return track(scene, 0.12);
}

// The squeeze of the scene itself, 2 mm of the ring's 20 mm: every blood particle stays well
// inside (w >= 0.9; measured min 0.959).
TEST(VesselLumen2D, SqueezedBloodStaysWellInside) {
  const Lumen l = squeeze_section(0.002);
  std::printf("2D section, 2 mm squeeze: w in [%.3f, %.3f], leaked %zu\n", l.min_w, l.max_w,
              l.leaked);
  ASSERT_TRUE(l.completed);
  EXPECT_GE(l.min_w, 0.9) << "at t = " << l.t_min;
  EXPECT_EQ(l.leaked, 0u);
}

// A crush of 7 mm (the deepest the filled section takes: at 10 mm the blood is forced through the
// wall and the run fails, see stability_vessel_hard_cases): the blood is pressed against the wall
// (measured min w 0.872, at 3-7 mm 0.87-0.895: blood within about 0.35 l0 of the lining) but never
// past it, w > 1/2, and nothing leaks.
TEST(VesselLumen2D, CrushedBloodNeverCrossesTheLining) {
  const Lumen l = squeeze_section(0.007);
  std::printf("2D section, 7 mm crush: w in [%.3f, %.3f], leaked %zu\n", l.min_w, l.max_w,
              l.leaked);
  ASSERT_TRUE(l.completed);
  EXPECT_GT(l.min_w, 0.5) << "at t = " << l.t_min;
  EXPECT_EQ(l.leaked, 0u);
}

// A 3D vessel in miniature: an elastic tube (18 mm across, 3 mm wall, 24 mm long, E = 100 kPa) on
// a support, a jaw above it. `ends`: "open" (open_ends, blood to the ends, closed by two fixed
// clamp blocks the detector lists in closed_by, as an open vessel held at its ends) or "capped"
// (the tube's own 3 mm end caps close it, blood inside them, the clamps outside; as
// config/scenes/vessel.yaml). The jaw squeezes 3 mm in 0.06 s and holds to 0.08 s.
std::string tube_scene(const std::string& ends, bool closed_by, double spacing) {
  const bool open = ends == "open";
  return R"(
name: tube_lumen
dimension: 3
spacing: )" +
         std::to_string(spacing) +
         R"(
time_step: {mode: adaptive, max_dt: 0.001, courant: 0.2}
pressure: {solver: cg, preconditioner: jacobi, tolerance: 1.0e-6}
materials:
  blood: {behaviour: fluid, density: 1050.0, viscosity: 3.5e-6}
  wall: {behaviour: elastic_solid, density: 1100.0, youngs_modulus: 1.0e5, poisson_ratio: 0.45}
  clamp: {behaviour: fixed_wall}
  steel: {behaviour: kinematic_tool}
bodies:
  - {name: vessel, material: wall, shape: tube, base: [0.0, 0.0, 0.0], axis: [1.0, 0.0, 0.0],
     radius: 0.009, length: 0.024, thickness: 0.003, open_ends: )" +
         (open ? "true" : "false") + R"(}
  - {name: blood, material: blood, shape: cylinder, axis: [1.0, 0.0, 0.0], radius: 0.006, )" +
         (open ? "base: [0.0, 0.0, 0.0], length: 0.024}"
               : "base: [0.003, 0.0, 0.0], length: 0.018}") +
         R"(
  - {name: clamp_left, material: clamp, shape: box, min: [-0.003, -0.0095, -0.0095],
     max: [0.0, 0.0095, 0.0095], fill: block}
  - {name: clamp_right, material: clamp, shape: box, min: [0.024, -0.0095, -0.0095],
     max: [0.027, 0.0095, 0.0095], fill: block}
tools:
  - {name: support, material: steel, shape: box, min: [-0.006, -0.003, -0.0105],
     max: [0.006, 0.0, 0.0105], pose: {position: [0.012, -0.0095, 0.0]}, layers: 2}
  - name: jaw
    material: steel
    shape: box
    min: [-0.006, 0.0, -0.0105]
    max: [0.006, 0.003, 0.0105]
    pose: {position: [0.012, 0.0095, 0.0]}
    layers: 2
    max_speed: 1.0
    trajectory:
      - {t: 0.06, position: [0.012, 0.0065, 0.0]}
      - {t: 0.08, position: [0.012, 0.0065, 0.0]}
effects:
  - {type: viscosity}
  - {type: elasticity, anchors: [clamp], damping: 2.0e-3}
  - {type: contact}
  - {type: bleeding, material: blood, wall: wall)" +
         (closed_by ? ", closed_by: [clamp]" : "") + R"(}
)";
}

// The blood's winding numbers after the first step: (min, max) over the blood within 2 mm of the
// tube's ends, and over all of it.
struct EndsAndAll {
  double ends_min = 1e300, ends_max = -1e300, all_min = 1e300, all_max = -1e300;
};
EndsAndAll at_start(bool closed_by) {
  Scene scene =
      load_scene_text(tube_scene("open", closed_by, 0.0015), "tube", EffectRegistry::builtin());
  scene.stepper->step();
  const World& w = *scene.world;
  const Index blood = w.material_index("blood");
  const auto& winding = w.particles.scalar_field(Bleeding::kWinding);
  EndsAndAll r;
  for (std::size_t i = 0; i < w.particles.size(); ++i) {
    if (w.particles.material[i] != blood) continue;
    const double x = w.particles.position[i].x();
    r.all_min = std::min(r.all_min, winding[i]);
    r.all_max = std::max(r.all_max, winding[i]);
    if (x < 0.002 || x > 0.022) {
      r.ends_min = std::min(r.ends_min, winding[i]);
      r.ends_max = std::max(r.ends_max, winding[i]);
    }
  }
  return r;
}

// Open ends: the clamps close the lumen only as closed_by. Without it the lining has two holes
// the size of the lumen, and the blood near them sees about half to three quarters of a closed
// surface (a point on the axis at the mouth of a long tube sees 1/2; measured 0.68-0.75), far
// below the 0.9 of the inside; with it, all blood is inside (measured 0.949-1.033).
TEST(VesselLumen3D, ClampsInClosedByCloseAnOpenTube) {
  const EndsAndAll with = at_start(true), without = at_start(false);
  std::printf(
      "3D open tube: closed_by clamps: w in [%.3f, %.3f] (ends [%.3f, %.3f]); without: "
      "ends [%.3f, %.3f]\n",
      with.all_min, with.all_max, with.ends_min, with.ends_max, without.ends_min, without.ends_max);
  ASSERT_LT(with.ends_min, 1e300) << "no blood at the tube's ends";
  EXPECT_GE(with.all_min, 0.9);
  EXPECT_LE(with.all_max, 1.1);
  EXPECT_LT(without.ends_max, 0.85) << "an open end is a hole in the lining";
  EXPECT_GT(without.ends_min, 0.5) << "still inside the tube's wall";
}

// Through a 3 mm squeeze of the tube the blood must stay inside (w > 1/2 for every blood particle
// at every step, nothing leaked). It does not on this engine: at l0 = 1 mm the capped tube presses
// a blood particle past its lining (min w 0.44 at 0.08 s), at 1.5 mm (two wall layers) 12
// particles leak through the side wall, and the open tube leaks 8 (1.5 mm) to 24 (1 mm) particles
// between the wall's ends and the clamps. Disabled in the default run; the label `limits` runs it
// (test/tests.cmake: limits_vessel_tube_squeeze).
TEST(VesselLumen3D, DISABLED_SqueezedTubeKeepsItsBlood) {
  for (const std::string ends : {"capped", "open"}) {
    Scene scene = load_scene_text(tube_scene(ends, true, 0.001), "tube", EffectRegistry::builtin());
    const Lumen l = track(scene, 0.08);
    std::printf(
        "3D %s tube, l0 = 1 mm, 3 mm squeeze: w in [%.3f, %.3f] (min at %.4f s), leaked "
        "%zu\n",
        ends.c_str(), l.min_w, l.max_w, l.t_min, l.leaked);
    EXPECT_TRUE(l.completed) << ends;
    EXPECT_GT(l.min_w, 0.5) << ends;
    EXPECT_EQ(l.leaked, 0u) << ends;
  }
}

}  // namespace
}  // namespace mps
