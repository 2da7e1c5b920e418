#pragma once
#include <cstdint>

namespace mps {

// What a particle is to the MPS algorithm (Fig. 2). The material's behaviour decides it.
enum class ParticleKind : std::uint8_t {
  Fluid,  // moves under all forces, takes part in the pressure Poisson equation
  Wall,   // fixed or prescribed motion, takes part in the PPE so fluid feels its pressure
  Dummy,  // behind walls: completes the number density, no pressure, no motion
  Solid,  // elastic solid: moved by its stress in sub-steps (Stepper::advance_solids), takes
          // part in the PPE like a wall (fluid feels it), and is pushed by the fluid's pressure
};

inline bool in_pressure_equation(ParticleKind k) {
  return k != ParticleKind::Dummy;
}
// Fluid particles: every fluid effect, the pressure correction and collisions move them.
inline bool moves_freely(ParticleKind k) {
  return k == ParticleKind::Fluid;
}
// Particles with dynamics of their own (fluid or elastic solid), as opposed to walls and tools
// whose motion is prescribed: they count for the Courant number and the stability checks.
inline bool has_dynamics(ParticleKind k) {
  return k == ParticleKind::Fluid || k == ParticleKind::Solid;
}

}  // namespace mps
