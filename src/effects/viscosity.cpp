#include "mps_sim/effects/viscosity.hpp"

#include <algorithm>

#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/mps/no_slip_mirror.hpp"

namespace mps {

void Viscosity::add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) {
  const World& w = ctx.world;
  const auto& p = w.particles;
  const auto n = static_cast<Index>(p.size());
  const bool mirror = mirror_ && p.has_field(kWallDistance);
  const std::vector<double>* depth = mirror ? &p.scalar_field(kWallDistance) : nullptr;
  const double re = w.re_laplacian();
  const double coef = ctx.ops.laplacian_coefficient();
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    if (!moves_freely(p.kind[i])) continue;
    const double nu = w.materials[p.material[i]].viscosity;
    if (nu <= 0.0) continue;
    if (!mirror) {
      acc[i] += nu * ctx.ops.laplacian(i, p.velocity);
      continue;
    }
    const double di = distance_to_wall(w, ctx.ops.neighbors(), i, *depth);
    Vec3 sum = Vec3::Zero();
    for (const Index* jp = ctx.ops.neighbors().begin(i); jp != ctx.ops.neighbors().end(i); ++jp) {
      const Index j = *jp;
      const double wij = weight(w.domain.displacement(p.position[i], p.position[j]).norm(), re);
      if (wij <= 0.0) continue;
      Vec3 uj = p.velocity[j];
      if (!moves_freely(p.kind[j])) {
        uj = mirrored_velocity(p.velocity[i], p.velocity[j], (*depth)[j], di,
                               1.5 * w.radii.laplacian);
      }
      sum += (uj - p.velocity[i]) * wij;
    }
    acc[i] += nu * coef * sum;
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
