#include "mps_sim/effects/gravity.hpp"

namespace mps {

void Gravity::add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) {
  const auto& kind = ctx.world.particles.kind;
  const auto n = static_cast<Index>(acc.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (moves_freely(kind[i])) acc[i] += g_;
  }
}

void Gravity::add_solid_acceleration(const SolidContext& ctx, std::vector<Vec3>& acc) {
  const auto& kind = ctx.world.particles.kind;
  const auto n = static_cast<Index>(acc.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (kind[i] == ParticleKind::Solid) acc[i] += g_;
  }
}

}  // namespace mps
