// Bad scene input gives one SceneError whose message is a single line that starts with
// "file:line: dotted.key:" and says what is wrong. Each case below changes
// one line of a valid scene, so the expected line number is known exactly.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <fstream>
#include <string>
#include <vector>

#include "mps_sim/scene/scene.hpp"
#include "mps_sim/scene/scene_error.hpp"

namespace mps {
namespace {

const std::vector<std::string> kValid = {
    /*  1 */ "name: bad",
    /*  2 */ "dimension: 2",
    /*  3 */ "spacing: 0.05",
    /*  4 */ "time_step: {mode: fixed, dt: 0.001}",
    /*  5 */ "materials:",
    /*  6 */ "  water: {behaviour: fluid, density: 1000.0}",
    /*  7 */ "  tank: {behaviour: fixed_wall}",
    /*  8 */ "bodies:",
    /*  9 */ "  - {name: water, material: water, shape: box, min: [0.0, 0.0], max: [0.3, 0.2]}",
    /* 10 */ "  - {name: tank, material: tank, shape: box, min: [0.0, 0.0], max: [0.3, 0.4],",
    /* 11 */ "     fill: hollow, open: [+y]}",
    /* 12 */ "effects:",
    /* 13 */ "  - {type: gravity, g: [0.0, -9.81]}",
};

// The valid scene with line `line` (1-based) replaced by `text` (which may hold several lines).
std::string with_line(int line, const std::string& text) {
  std::string out;
  for (std::size_t k = 0; k < kValid.size(); ++k) {
    out += (static_cast<int>(k) + 1 == line ? text : kValid[k]) + "\n";
  }
  return out;
}

// The message of the SceneError that loading `yaml` as "bad.yaml" throws ("" and a failure if
// it throws nothing or something else).
std::string error_of(const std::string& yaml) {
  try {
    load_scene_text(yaml, "bad.yaml", EffectRegistry::builtin());
  } catch (const SceneError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a SceneError: " << e.what();
    return "";
  }
  ADD_FAILURE() << "the scene loaded without error";
  return "";
}

// where: "bad.yaml:LINE: key" (the message must start with it); what: part of the explanation.
void expect_error(const std::string& yaml, const std::string& where, const std::string& what) {
  const std::string msg = error_of(yaml);
  SCOPED_TRACE("message: " + msg);
  EXPECT_EQ(msg.find('\n'), std::string::npos) << "not one line";
  EXPECT_EQ(msg.rfind(where + ":", 0), 0u) << "expected to start with '" << where << ":'";
  EXPECT_NE(msg.find(what), std::string::npos) << "expected to contain '" << what << "'";
}

TEST(SceneErrors, ValidSceneLoads) {
  const Scene s = load_scene_text(with_line(0, ""), "good.yaml", EffectRegistry::builtin());
  EXPECT_GT(s.world->count(ParticleKind::Fluid), 0u);
}

TEST(SceneErrors, UnknownTopLevelKey) {
  // A material property put at the top level: the message names the key and its own line (3).
  expect_error(with_line(2, "dimension: 2\nviscosity: 1.0e-6"), "bad.yaml:3: viscosity",
               "unknown key");
}

TEST(SceneErrors, UnknownNestedKey) {
  expect_error(with_line(6, "  water: {behaviour: fluid, density: 1000.0, viscosty: 1.0e-6}"),
               "bad.yaml:6: materials.water.viscosty", "unknown key");
  expect_error(with_line(4, "time_step: {mode: fixed, dtt: 0.001}"), "bad.yaml:4: time_step.dtt",
               "unknown key");
}

TEST(SceneErrors, NegativeDensity) {
  expect_error(with_line(6, "  water: {behaviour: fluid, density: -1000.0}"),
               "bad.yaml:6: materials.water.density", "must be > 0");
}

TEST(SceneErrors, ZeroSpacing) {
  expect_error(with_line(3, "spacing: 0"), "bad.yaml:3: spacing", "must be > 0");
  expect_error(with_line(3, "spacing: -0.01"), "bad.yaml:3: spacing", "must be > 0");
}

TEST(SceneErrors, UnknownEffect) {
  expect_error(with_line(13, "  - {type: gravityy, g: [0.0, -9.81]}"),
               "bad.yaml:13: effects[0].type", "unknown effect 'gravityy'");
}

TEST(SceneErrors, EffectMissingItsParameters) {
  expect_error(with_line(13, "  - {type: gravity}"), "bad.yaml:13: effects[0].g",
               "missing required key");
}

TEST(SceneErrors, EffectWithUnknownParameter) {
  expect_error(with_line(13, "  - {type: viscosity, nu: 1.0e-6}"), "bad.yaml:13: effects[0].nu",
               "unknown key");
}

// Inputs the fuzzer (scripts/fuzz.sh) found to escape the loader as something other than a
// one-line SceneError, or to run for seconds.
TEST(SceneErrors, FuzzerFindings) {
  // A list as a key, a map as a face name: both used to escape as YAML::Exception.
  expect_error(with_line(9, "  - {[name]: water}"), "bad.yaml:9: bodies[0]", "keys must be words");
  expect_error(with_line(11, "     fill: hollow, open: [{y: 1}]}"), "bad.yaml:11: bodies[1].open",
               "expected a list of faces");
  // A control character that the YAML parser quotes in its message stays escaped.
  const std::string escape = error_of(with_line(1, "name: \"a\\\x01\""));
  EXPECT_NE(escape.find("\\x01"), std::string::npos) << escape;
  // A tool 8 m long at l0 = 5 cm is 26,000 lattice sites that the memory estimate used to
  // leave out (it counted bodies only): it now refuses before filling them.
  const std::string big_tool =
      with_line(7, "  tank: {behaviour: fixed_wall}\n  steel: {behaviour: kinematic_tool}");
  expect_error(big_tool +
                   "tools:\n  - {name: t, material: steel, shape: box, min: [-1, -8], "
                   "max: [0, 0]}\nlimits: {max_memory_gb: 0.001}\n",
               "bad.yaml:3: spacing", "scene too large");
}

TEST(SceneErrors, ViscoelasticValues) {
  expect_error(with_line(13,
                         "  - {type: viscoelasticity, model: oldroyd, relaxation_time: 0.1, "
                         "polymer_viscosity: 1.0}"),
               "bad.yaml:13: effects[0].model",
               "expected ucm, giesekus, larson or ptt (got 'oldroyd')");
  expect_error(with_line(13,
                         "  - {type: viscoelasticity, model: ucm, relaxation_time: 0.1, "
                         "polymer_viscosity: 1.0, formulation: sqrt}"),
               "bad.yaml:13: effects[0].formulation", "expected stress or log_conformation");
  expect_error(with_line(13,
                         "  - {type: viscoelasticity, model: ucm, relaxation_time: 0.1, "
                         "polymer_viscosity: 1.0, artificial_stress: 2.0}"),
               "bad.yaml:13: effects[0].artificial_stress", "must be in [0, 1]");
  expect_error(with_line(13,
                         "  - {type: viscoelasticity, model: ucm, relaxation_time: 0.1, "
                         "polymer_viscosity: 1.0, surface_traction: yes_please}"),
               "bad.yaml:13: effects[0].surface_traction",
               "expected none, symmetric or pressure (got 'yes_please')");
  expect_error(with_line(13,
                         "  - {type: viscoelasticity, model: ucm, relaxation_time: 0.1, "
                         "polymer_viscosity: 1.0, velocity_gradient: exact}"),
               "bad.yaml:13: effects[0].velocity_gradient", "expected mps or renormalised");
  expect_error(with_line(13,
                         "  - {type: viscoelasticity, model: ucm, relaxation_time: 0.1, "
                         "polymer_viscosity: 1.0, stress_divergence: symmetric}"),
               "bad.yaml:13: effects[0].stress_divergence", "expected mps or renormalised");
}

// A key the chosen viscoelastic model does not use is refused, naming the model it is for, and
// the chosen model's own keys are required.
TEST(SceneErrors, ViscoelasticKeysArePerModel) {
  const std::string effect =
      "  - {type: viscoelasticity, relaxation_time: 0.1, polymer_viscosity: 1.0, model: ";
  expect_error(with_line(13, effect + "larson, zeta: 0.01, modulus: 10.0, alpha: 0.5}"),
               "bad.yaml:13: effects[0].alpha", "is for model: giesekus");
  expect_error(with_line(13, effect + "giesekus, alpha: 0.5, zeta: 0.01}"),
               "bad.yaml:13: effects[0].zeta", "is for model: larson");
  expect_error(with_line(13, effect + "ucm, epsilon: 0.01}"), "bad.yaml:13: effects[0].epsilon",
               "is for model: ptt");
  expect_error(with_line(13, effect + "larson, zeta: 0.01}"), "bad.yaml:13: effects[0].modulus",
               "missing required key");
  expect_error(with_line(13, effect + "ucm, wall_surface_pressure: false}"),
               "bad.yaml:13: effects[0].wall_surface_pressure",
               "is for surface_traction: pressure");
}

TEST(SceneErrors, PressureAndTimeStepChoices) {
  expect_error(with_line(4, "time_step: {mode: fixed, dt: 0.001}\npressure: {solver: lu}"),
               "bad.yaml:5: pressure.solver", "expected cholmod or cg (got 'lu')");
  expect_error(with_line(4, "time_step: {mode: fixed, dt: 0.001, max_dt: 0.01}"),
               "bad.yaml:4: time_step.max_dt", "is for mode: adaptive");
  expect_error(with_line(4, "time_step: {mode: fixed}"), "bad.yaml:4: time_step.dt",
               "missing required key");
}

TEST(SceneErrors, ShiftingAndJitterValues) {
  expect_error(with_line(4, "time_step: {mode: fixed, dt: 0.001}\nshifting: {method: isotropic}"),
               "bad.yaml:5: shifting.method", "expected none or fickian");
  expect_error(with_line(4, "time_step: {mode: fixed, dt: 0.001}\nshifting: {coefficient: 0.9}"),
               "bad.yaml:5: shifting.coefficient", "must be in (0, 0.5]");
  expect_error(with_line(9,
                         "  - {name: water, material: water, shape: box, min: [0.0, 0.0], "
                         "max: [0.3, 0.2], jitter: 0.5}"),
               "bad.yaml:9: bodies[0].jitter", "must be in [0, 0.25]");
  expect_error(with_line(11, "     fill: hollow, open: [+y], jitter: 0.1}"),
               "bad.yaml:11: bodies[1].jitter", "not walls");
  expect_error(with_line(9,
                         "  - {name: water, material: water, shape: box, min: [0.0, 0.0], "
                         "max: [0.3, 0.2], jitter_seed: 3}"),
               "bad.yaml:9: bodies[0].jitter_seed", "is for a body with jitter");
}

TEST(SceneErrors, SurfaceTensionValues) {
  expect_error(with_line(13, "  - {type: surface_tension}"), "bad.yaml:13: effects[0].coefficient",
               "missing required key");
  expect_error(with_line(13, "  - {type: surface_tension, coefficient: -0.07}"),
               "bad.yaml:13: effects[0].coefficient", "> 0");
  expect_error(with_line(13, "  - {type: surface_tension, coefficient: 0.07, radius: 5.0}"),
               "bad.yaml:13: effects[0].radius", "largest kernel radius");
  expect_error(with_line(13, "  - {type: surface_tension, coefficient: 0.07, wall_colour: 2}"),
               "bad.yaml:13: effects[0].wall_colour", "[0, 1]");
  expect_error(with_line(13, "  - {type: surface_tension, coefficient: 0.07, materials: [tank]}"),
               "bad.yaml:13: effects[0].materials", "not a fluid");
  expect_error(with_line(13, "  - {type: surface_tension, coefficient: 0.07, materials: [oil]}"),
               "bad.yaml:13: effects[0].materials", "unknown material 'oil'");
  expect_error(with_line(4,
                         "time_step: {mode: fixed, dt: 0.001}\npressure: {surface_detector: "
                         "colour}"),
               "bad.yaml:5: pressure.surface_detector", "expected number_density or occupancy");
}

TEST(SceneErrors, MultiphaseOptions) {
  expect_error(with_line(4,
                         "time_step: {mode: fixed, dt: 0.001}\npressure: {multiphase_gradient: "
                         "harmonic}"),
               "bad.yaml:5: pressure.multiphase_gradient", "expected smoothed or pairwise");
  expect_error(with_line(4,
                         "time_step: {mode: fixed, dt: 0.001}\npressure: {relaxation_time: "
                         "-0.01}"),
               "bad.yaml:5: pressure.relaxation_time", ">= 0");
  expect_error(with_line(4,
                         "time_step: {mode: fixed, dt: 0.001}\ncollision: {light_distance: "
                         "-0.7}"),
               "bad.yaml:5: collision.light_distance", ">= 0");
}

TEST(SceneErrors, BubbleValues) {
  expect_error(with_line(13, "  - {type: bubble, air: foam, liquid: water}"),
               "bad.yaml:13: effects[0].air", "unknown material 'foam'");
  expect_error(with_line(13, "  - {type: bubble, air: water, liquid: water}"),
               "bad.yaml:13: effects[0].liquid", "must differ from air");
  expect_error(with_line(13, "  - {type: bubble, air: tank, liquid: water}"),
               "bad.yaml:13: effects[0].air", "not a fluid");
  const std::string two_fluids = with_line(
      6, "  water: {behaviour: fluid, density: 1000.0}\n  air: {behaviour: fluid, density: 1.2}");
  std::string bad_up = two_fluids;
  bad_up.replace(bad_up.find("  - {type: gravity"), std::string::npos,
                 "  - {type: bubble, air: air, liquid: water, up: [0.0, 0.0]}\n");
  expect_error(bad_up, "bad.yaml:14: effects[0].up", "must not be zero");
  std::string no_effect = two_fluids + "probes:\n  - {type: bubble_air}\n";
  expect_error(no_effect, "bad.yaml:16: probes[0].type", "needs the bubble effect");
}

TEST(SceneErrors, InflowOutflowValues) {
  const std::string inlet =
      "  - {type: inflow, material: water, region: {min: [0.0, 0.0], max: "
      "[0.05, 0.2]}, speed: 0.1, direction: ";
  expect_error(with_line(13, inlet + "+z}"), "bad.yaml:13: effects[0].direction",
               "expected +x, -x, +y, -y (got '+z')");
  expect_error(with_line(13, inlet + "+x, amplitude: 1.5}"), "bad.yaml:13: effects[0].amplitude",
               "[0, 1)");
  // The inlet's cross-section is the blood's in its region at the start: an empty region has none.
  expect_error(with_line(13,
                         "  - {type: inflow, material: water, region: {min: [0.5, 0.5], max: "
                         "[0.6, 0.6]}, speed: 0.1, direction: +x}"),
               "bad.yaml:13: effects[0].region", "holds no particle of its material");
  expect_error(with_line(13,
                         "  - {type: outflow, material: water, region: {min: [0.3, 0.0], "
                         "max: [0.2, 0.2]}}"),
               "bad.yaml:13: effects[0].region", "max must exceed min");
  expect_error(with_line(13,
                         "  - {type: outflow, material: tank, region: {min: [0.2, 0.0], "
                         "max: [0.3, 0.2]}}"),
               "bad.yaml:13: effects[0].material", "not a fluid");
}

TEST(SceneErrors, ElasticSolidValues) {
  // Poisson's ratio 0.5 (incompressible: no finite Lame lambda), a missing Young's modulus, an
  // elastic body without the elasticity effect, an anchor that is not a fixed wall.
  expect_error(with_line(7,
                         "  tank: {behaviour: elastic_solid, density: 1100, youngs_modulus: 1e5, "
                         "poisson_ratio: 0.5}"),
               "bad.yaml:7: materials.tank.poisson_ratio", "(-1, 0.5)");
  expect_error(
      with_line(7, "  tank: {behaviour: elastic_solid, density: 1100, poisson_ratio: 0.3}"),
      "bad.yaml:7: materials.tank.youngs_modulus", "missing required key");
  // The tank made an elastic solid (a hollow elastic body needs its thickness).
  std::string elastic = with_line(
      7,
      "  tank: {behaviour: elastic_solid, density: 1100, youngs_modulus: 1e5, poisson_ratio: 0.3}");
  elastic.replace(elastic.find("fill: hollow,"), 13, "fill: hollow, thickness: 0.1,");
  expect_error(elastic, "bad.yaml", "list the elasticity effect");
  expect_error(elastic + "  - {type: elasticity, anchors: [water]}\n",
               "bad.yaml:14: effects[1].anchors", "must be a fixed_wall");
}

TEST(SceneErrors, RuptureAndBleedingValues) {
  // The tank made an elastic solid, as above; then a negative rupture threshold, cuts with no
  // radius or a point of the wrong dimension, a bleeding detector on a material that is not a
  // fluid, and a leaked_volume probe without the detector.
  std::string elastic = with_line(
      7,
      "  tank: {behaviour: elastic_solid, density: 1100, youngs_modulus: 1e5, poisson_ratio: 0.3}");
  elastic.replace(elastic.find("fill: hollow,"), 13, "fill: hollow, thickness: 0.1,");
  expect_error(elastic + "  - {type: elasticity, rupture_strain: -0.1}\n",
               "bad.yaml:14: effects[1].rupture_strain", "must be > 0");
  expect_error(elastic + "  - {type: elasticity, cuts: [{t: 0.1, point: [0.1, 0.1], radius: 0}]}\n",
               "bad.yaml:14: effects[1].cuts[0].radius", "must be > 0");
  expect_error(
      elastic + "  - {type: elasticity, cuts: [{t: 0.1, point: [0.1, 0.1, 0.1], radius: 0.01}]}\n",
      "bad.yaml:14: effects[1].cuts[0].point", "expected a list of 2 numbers");
  expect_error(
      elastic + "  - {type: elasticity, cuts: [{t: -1, point: [0.1, 0.1], radius: 0.01}]}\n",
      "bad.yaml:14: effects[1].cuts[0].t", "must be >= 0");
  expect_error(
      elastic + "  - {type: elasticity}\n  - {type: bleeding, material: tank, wall: tank}\n",
      "bad.yaml:15: effects[2].material", "is not a fluid");
  expect_error(
      elastic + "  - {type: elasticity}\n  - {type: bleeding, material: water, wall: water}\n",
      "bad.yaml:15: effects[2].wall", "is not an elastic_solid");
  expect_error(elastic + "  - {type: elasticity}\nprobes:\n  - {type: leaked_volume}\n",
               "bad.yaml:16: probes[0].type", "needs the bleeding effect");
}

// Caps this process's address space while alive, so that a loader that allocated the scene
// instead of refusing it would get std::bad_alloc (a failed test) instead of exhausting memory.
class AddressSpaceCap {
 public:
  explicit AddressSpaceCap(double extra_bytes) {
    ok_ = getrlimit(RLIMIT_AS, &old_) == 0;
    long pages = 0;
    std::ifstream("/proc/self/statm") >> pages;
    if (!ok_ || pages <= 0) return;
    const double used = static_cast<double>(pages) * static_cast<double>(sysconf(_SC_PAGESIZE));
    rlimit cap = old_;
    const double want = used + extra_bytes;
    if (old_.rlim_max == RLIM_INFINITY || want < static_cast<double>(old_.rlim_max)) {
      cap.rlim_cur = static_cast<rlim_t>(want);
      ok_ = setrlimit(RLIMIT_AS, &cap) == 0;
    }
  }
  ~AddressSpaceCap() {
    if (ok_) setrlimit(RLIMIT_AS, &old_);
  }

 private:
  rlimit old_{};
  bool ok_ = false;
};

TEST(SceneErrors, SceneTooLargeForMemory) {
  // 0.3 m x 0.4 m at 1 micron: ~1e11 particles, ~1e14 bytes: refused from the estimate, before
  // any particle is made. The cap gives the loader 2 GiB more address space than it has now.
  const AddressSpaceCap cap(2.0 * (1ULL << 30));
  expect_error(with_line(3, "spacing: 1.0e-6"), "bad.yaml:3: spacing", "scene too large");
}

TEST(SceneErrors, SceneLargerThanItsMemoryLimit) {
  // A small scene (~250 particles, ~0.3 MB) with a 10 kB limit: refused whatever this machine has.
  expect_error(with_line(13, kValid[12] + "\nlimits: {max_memory_gb: 1.0e-5}"),
               "bad.yaml:3: spacing", "limits.max_memory_gb");
}

TEST(SceneErrors, UnknownMaterialInBody) {
  expect_error(
      with_line(9,
                "  - {name: water, material: blood, shape: box, min: [0.0, 0.0], max: [0.3, 0.2]}"),
      "bad.yaml:9: bodies[0].material", "unknown material 'blood'");
}

TEST(SceneErrors, WrongVectorLength) {
  expect_error(with_line(9,
                         "  - {name: water, material: water, shape: box, min: [0.0, 0.0, 0.0], "
                         "max: [0.3, 0.2]}"),
               "bad.yaml:9: bodies[0].min", "expected a list of 2 numbers");
  expect_error(with_line(13, "  - {type: gravity, g: [0.0, 0.0, -9.81]}"),
               "bad.yaml:13: effects[0].g", "expected a list of 2 numbers");
}

TEST(SceneErrors, YamlSyntaxError) {
  // An unclosed flow sequence; there is no key to name, but the file and the line are given.
  const std::string msg = error_of(with_line(
      9, "  - {name: water, material: water, shape: box, min: [0.0, 0.0, max: [0.3, 0.2]}"));
  EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
  EXPECT_EQ(msg.rfind("bad.yaml:9: YAML syntax error", 0), 0u) << msg;
}

TEST(SceneErrors, MissingFile) {
  const std::string path = "/nonexistent/dir/scene.yaml";
  try {
    load_scene(path, EffectRegistry::builtin());
    ADD_FAILURE() << "no error";
  } catch (const SceneError& e) {
    const std::string msg = e.what();
    EXPECT_EQ(msg.find('\n'), std::string::npos);
    EXPECT_EQ(msg.rfind(path, 0), 0u) << msg;
  }
}

}  // namespace
}  // namespace mps
