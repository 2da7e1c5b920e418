#pragma once
// A material: what its particles are made of and how they behave.
#include <string>

#include "mps_sim/core/particle_kind.hpp"
#include "mps_sim/core/types.hpp"

namespace mps {

enum class Behaviour {
  Fluid,          // incompressible Newtonian fluid (Eq. 15)
  FixedWall,      // rigid wall with wall + dummy layers; may slide at a prescribed velocity
  KinematicTool,  // rigid tool moved by poses (scene trajectory or ROS); see ToolSet
  ElasticSolid,   // linear-elastic solid (Eq. 40-41), moved by the elasticity effect
};

struct Material {
  std::string name;
  Behaviour behaviour = Behaviour::Fluid;
  double density = 1000.0;            // rho0, kg/m^3
  double viscosity = 0.0;             // kinematic viscosity nu, m^2/s
  Vec3 wall_velocity = Vec3::Zero();  // prescribed velocity of a wall (no-slip value)
  double youngs_modulus = 0.0;        // E, Pa (elastic solids)
  double poisson_ratio = 0.0;         // nu, in (-1, 0.5) (elastic solids)

  // Lame parameters of Eq. 41.
  double lame_lambda() const {
    return poisson_ratio * youngs_modulus / ((1.0 + poisson_ratio) * (1.0 - 2.0 * poisson_ratio));
  }
  double shear_modulus() const { return youngs_modulus / (2.0 * (1.0 + poisson_ratio)); }
};

const char* behaviour_name(Behaviour b);

}  // namespace mps
