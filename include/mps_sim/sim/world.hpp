#pragma once
// The world: everything that is simulated (particles, materials, domain, time), kept apart
// from the algorithms that advance it (the Stepper and its effects).
#include <string>
#include <vector>

#include "mps_sim/mps/domain.hpp"
#include "mps_sim/mps/particles.hpp"
#include "mps_sim/mps/reference_density.hpp"
#include "mps_sim/sim/material.hpp"
#include "mps_sim/sim/tool_set.hpp"

namespace mps {

struct World {
  Domain domain;
  double spacing = 0.0;  // l0, the initial particle distance
  KernelRadii radii;     // in units of l0
  ReferenceDensity reference;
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
  // Recomputes n0 and lambda from the lattice (after spacing or radii change).
  void update_reference_density();
  std::size_t count(ParticleKind k) const;
};

}  // namespace mps
