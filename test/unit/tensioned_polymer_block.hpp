#pragma once
// Test scaffolding shared by the viscoelastic effect's unit tests: a 2D lattice block of UCM
// polymer (30 x 10 mm, l0 = 1 mm) at rest, and the effect's acceleration of every particle when
// the block holds a uniform polymer tension tau_xx = kT.
#include <algorithm>
#include <string>
#include <vector>

#include "mps_sim/effects/viscoelastic/viscoelastic_stress.hpp"
#include "mps_sim/mps/operators.hpp"
#include "mps_sim/scene/effect_registry.hpp"
#include "mps_sim/scene/scene.hpp"

namespace mps::test {

inline constexpr double kL0 = 0.001, kT = 200.0, kRho = 1000.0;
inline constexpr double kWidth = 0.03, kHeight = 0.01;

// The block; `options` are more keys of the viscoelasticity effect ("surface_traction: symmetric"),
// `scene_keys` more top-level lines of the scene ("pressure: {compressibility: 0.0}").
inline Scene tensioned_polymer_block(const std::string& options,
                                     const std::string& scene_keys = "") {
  return load_scene_text(R"(
name: polymer_block
dimension: 2
spacing: 0.001
time_step: {mode: fixed, dt: 1.0e-6}
materials:
  polymer: {behaviour: fluid, density: 1000.0, viscosity: 1.0e-3}
bodies:
  - {name: block, material: polymer, shape: box, min: [0.0, 0.0], max: [0.03, 0.01]}
effects:
  - {type: viscoelasticity, model: ucm, relaxation_time: 0.1, polymer_viscosity: 10.0, )" +
                             options + "}\n" + scene_keys + "\n",
                         "polymer_block", EffectRegistry::builtin());
}

// The viscoelastic acceleration of every particle with tau_xx = kT everywhere, at rest.
inline std::vector<Vec3> tension_acceleration(Scene& s) {
  World& w = *s.world;
  auto& tau_xx = w.particles.scalar_field("tau_xx");
  std::fill(tau_xx.begin(), tau_xx.end(), kT);
  NeighborSearch neighbors;
  neighbors.build(w.particles.position, w.domain, (w.radii.largest() + 0.3) * kL0);
  const MpsOperators ops(w, neighbors);
  std::vector<Vec3> acc(w.particles.size(), Vec3::Zero());
  for (const auto& e : s.stepper->pipeline()) {
    if (dynamic_cast<const ViscoelasticStress*>(e.get())) {
      e->add_acceleration(EffectContext{w, ops, 1e-9}, acc);
    }
  }
  return acc;
}

}  // namespace mps::test
