#include "mps_sim/effects/no_penetration.hpp"

#include "mps_sim/mps/wall_surface.hpp"

namespace mps {

NoPenetration::NoPenetration(World& world, Settings settings) : settings_(std::move(settings)) {
  if (world.materials[settings_.wall].behaviour == Behaviour::ElasticSolid) {
    lining_.emplace(world, settings_.blood, settings_.wall, settings_.closed_by);
  } else {
    std::vector<char> walls(world.materials.size(), 0);
    walls[settings_.wall] = 1;
    add_wall_surface_normals(world, walls);
  }
}

void NoPenetration::end_step(const EffectContext& ctx, EventLog& events) {
  (void)events;
  World& w = ctx.world;
  auto& p = w.particles;
  const auto& nb = ctx.ops.neighbors();
  // Only an intact lining holds the blood in: at a breach (a broken bond) it leaves.
  if (lining_) lining_->area_vectors(w, nb, 0.0, area_);
  const std::vector<Vec3>& area = lining_ ? area_ : p.vector_field(kWallSurfaceNormal);
  const auto n = static_cast<Index>(p.size());
  const double re = w.re_number_density();
  const double gap = settings_.gap * w.spacing;
  shift_.assign(n, Vec3::Zero());
  std::size_t moved = 0;
#pragma omp parallel for schedule(dynamic, 256) reduction(+ : moved)
  for (Index b = 0; b < n; ++b) {
    if (p.kind[b] != ParticleKind::Fluid || p.material[b] != settings_.blood) continue;
    Index nearest = -1;
    double nearest2 = re * re;
    for (const Index* jp = nb.begin(b); jp != nb.end(b); ++jp) {
      if (area[*jp].squaredNorm() == 0.0) continue;
      const double r2 = w.domain.displacement(p.position[*jp], p.position[b]).squaredNorm();
      if (r2 < nearest2) nearest2 = r2, nearest = *jp;
    }
    if (nearest < 0) continue;
    const Vec3 normal = area[nearest].normalized();
    const double d = w.domain.displacement(p.position[nearest], p.position[b]).dot(normal);
    if (d <= -gap) continue;
    shift_[b] = -(d + gap) * normal;
    const double outward = (p.velocity[b] - p.velocity[nearest]).dot(normal);
    if (outward > 0.0) p.velocity[b] -= outward * normal;
    ++moved;
  }
  if (moved == 0) return;
#pragma omp parallel for schedule(static)
  for (Index b = 0; b < n; ++b) p.position[b] += shift_[b];
  corrections_ += moved;
}

}  // namespace mps
