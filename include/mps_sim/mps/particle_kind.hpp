#pragma once
#include <cstdint>

namespace mps {

// What a particle is to the MPS algorithm (Fig. 2). The material's behaviour decides it.
enum class ParticleKind : std::uint8_t {
  Fluid,  // moves under all forces, takes part in the pressure Poisson equation
  Wall,   // fixed or prescribed motion, takes part in the PPE so fluid feels its pressure
  Dummy,  // behind walls: completes the number density, no pressure, no motion
};

inline bool in_pressure_equation(ParticleKind k) {
  return k != ParticleKind::Dummy;
}
inline bool moves_freely(ParticleKind k) {
  return k == ParticleKind::Fluid;
}

}  // namespace mps
