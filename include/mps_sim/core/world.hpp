#pragma once
// The world: everything that is simulated (particles, materials, domain, time), kept apart
// from the algorithms that advance it (the Stepper and its effects).
#include <string>
#include <vector>

#include "mps_sim/core/domain.hpp"
#include "mps_sim/core/kernel_radii.hpp"
#include "mps_sim/core/material.hpp"
#include "mps_sim/core/particles.hpp"
#include "mps_sim/core/tool_set.hpp"

namespace mps {

struct World {
  Domain domain;
  double spacing = 0.0;        // l0, the initial particle distance
  KernelRadii radii;           // in units of l0
  ReferenceDensity reference;  // n0 and lambda: mps::update_reference_density
  std::vector<Material> materials;
  Particles particles;
  ToolSet tools;  // kinematic tools and their wrenches (empty if the scene has none)
  double time = 0.0;
  std::int64_t step = 0;

  int dimension() const { return domain.dimension; }
  double re_number_density() const { return radii.number_density * spacing; }
  double re_gradient() const { return radii.gradient * spacing; }
  double re_laplacian() const { return radii.laplacian * spacing; }
  // Index of the material called name, or -1.
  Index material_index(const std::string& name) const;
  std::size_t count(ParticleKind k) const;
};

}  // namespace mps
