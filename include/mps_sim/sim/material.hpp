#pragma once
// A material: what its particles are made of and how they behave.
#include <string>

#include "mps_sim/mps/particle_kind.hpp"
#include "mps_sim/mps/types.hpp"

namespace mps {

enum class Behaviour {
  Fluid,          // incompressible Newtonian fluid (Eq. 15)
  FixedWall,      // rigid wall with wall + dummy layers; may slide at a prescribed velocity
  KinematicTool,  // rigid tool moved by poses (scene trajectory or ROS); see ToolSet
};

struct Material {
  std::string name;
  Behaviour behaviour = Behaviour::Fluid;
  double density = 1000.0;            // rho0, kg/m^3
  double viscosity = 0.0;             // kinematic viscosity nu, m^2/s
  Vec3 wall_velocity = Vec3::Zero();  // prescribed velocity of a wall (no-slip value)
};

const char* behaviour_name(Behaviour b);

}  // namespace mps
