#pragma once
// The wrench the simulated bodies exert on each kinematic tool, measured after the pressure
// correction: the pressure force of the fluid, summed over fluid-tool pairs with the symmetric
// (momentum-conserving) form of the MPS gradient,
//   F_ij = V d/n0 (p_i + p_j) r_ij w_ij / r_ij^2
// (an antisymmetric pair force, so Newton's third law holds pair by pair; for a submerged body at
// rest it gives Archimedes' buoyancy), plus the contact reactions the contact effect (Eq. 43)
// added to the ToolSet during the step. The stepper moves the fluid with the minimum-pressure
// form (Eq. 19 with p-hat), whose pair forces are not antisymmetric and do not integrate to the
// surface force. Force and torque about the tool origin, stored in the tool frame.
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/neighbor_search.hpp"

namespace mps {

class ToolWrenchMeasurement {
 public:
  // Sets every tool's wrench in world.tools.
  void measure(World& world, const NeighborSearch& neighbors);

 private:
  std::vector<Vec3> force_, torque_;  // per tool, scratch
};

}  // namespace mps
