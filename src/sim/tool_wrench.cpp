#include "mps_sim/sim/tool_wrench.hpp"

#include <cmath>

#include "mps_sim/mps/operators.hpp"

namespace mps {

void ToolWrenchMeasurement::measure(World& world, const NeighborSearch& neighbors) {
  ToolSet& tools = world.tools;
  if (tools.size() == 0) return;
  const auto& p = world.particles;
  const auto& index = p.scalar_field(ToolSet::kToolIndex);
  const MpsOperators ops(world, neighbors);
  const double volume = std::pow(world.spacing, world.dimension());
  std::vector<Vec3>& force = force_;
  std::vector<Vec3>& torque = torque_;
  force.assign(tools.size(), Vec3::Zero());
  torque.assign(tools.size(), Vec3::Zero());
  for (std::size_t j = 0; j < p.size(); ++j) {
    const int k = static_cast<int>(index[j]);
    if (k < 0 || p.kind[j] == ParticleKind::Dummy) continue;
    Vec3 f = Vec3::Zero();
    for (const Index* ip = neighbors.begin(j); ip != neighbors.end(j); ++ip) {
      if (moves_freely(p.kind[*ip])) f += ops.pressure_pair_term(*ip, static_cast<Index>(j));
    }
    f *= volume * ops.gradient_coefficient();
    force[k] += f;
    torque[k] += (p.position[j] - tools.tool(k).pose.position).cross(f);
  }
  const auto& contact_force = tools.contact_forces();
  const auto& contact_torque = tools.contact_torques();
  for (std::size_t k = 0; k < tools.size() && k < contact_force.size(); ++k) {
    force[k] += contact_force[k];
    torque[k] += contact_torque[k];
  }
  for (std::size_t k = 0; k < tools.size(); ++k) {
    const auto inv = tools.tool(static_cast<int>(k)).pose.orientation.conjugate();
    tools.set_wrench(static_cast<int>(k), Wrench{inv * force[k], inv * torque[k]});
  }
}

}  // namespace mps
