#include "mps_sim/effects/viscosity.hpp"

#include <algorithm>

namespace mps {

std::unique_ptr<Effect> Viscosity::create(const ParamReader& params, World& world) {
  params.expect_keys({"type"});
  (void)world;
  return std::make_unique<Viscosity>();
}

void Viscosity::add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) {
  const auto& p = ctx.world.particles;
  const auto& materials = ctx.world.materials;
  const auto n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!moves_freely(p.kind[i])) continue;
    const double nu = materials[p.material[i]].viscosity;
    if (nu > 0.0) acc[i] += nu * ctx.ops.laplacian(i, p.velocity);
  }
}

TimeStepLimit Viscosity::time_step_limit(const World& world) const {
  double nu_max = 0.0;
  for (const auto& m : world.materials) {
    if (m.behaviour == Behaviour::Fluid) nu_max = std::max(nu_max, m.viscosity);
  }
  TimeStepLimit limit;
  limit.reason = "viscous";
  if (nu_max > 0.0) limit.dt = 0.5 * world.reference.lambda / (2.0 * world.dimension() * nu_max);
  return limit;
}

}  // namespace mps
