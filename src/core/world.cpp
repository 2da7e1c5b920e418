#include "mps_sim/core/world.hpp"

#include <algorithm>

namespace mps {

const char* behaviour_name(Behaviour b) {
  switch (b) {
    case Behaviour::Fluid:
      return "fluid";
    case Behaviour::FixedWall:
      return "fixed_wall";
    case Behaviour::KinematicTool:
      return "kinematic_tool";
    case Behaviour::ElasticSolid:
      return "elastic_solid";
  }
  return "?";
}

Index World::material_index(const std::string& name) const {
  for (std::size_t m = 0; m < materials.size(); ++m) {
    if (materials[m].name == name) return static_cast<Index>(m);
  }
  return -1;
}

std::size_t World::count(ParticleKind k) const {
  return static_cast<std::size_t>(std::count(particles.kind.begin(), particles.kind.end(), k));
}

}  // namespace mps
