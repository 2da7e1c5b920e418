#include "mps_sim/sim/particle_collision.hpp"

#include <algorithm>

namespace mps {

ParticleCollision::ParticleCollision(World& world, const NeighborSearch& neighbors,
                                     CollisionSettings settings, double heaviest_fluid)
    : world_(world), neighbors_(neighbors), settings_(settings), heaviest_fluid_(heaviest_fluid) {}

void ParticleCollision::apply() {
  if (!settings_.enabled) return;
  // Koshizuka's sample code: approaching pairs closer than the collision distance exchange
  // momentum with a restitution coefficient; walls have infinite mass.
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  const double dc_fluid = settings_.distance * world_.spacing;
  const double dc_solid = settings_.solid_distance * world_.spacing;
  const double dc_light =
      settings_.light_distance > 0.0 ? settings_.light_distance * world_.spacing : dc_fluid;
  const double dc_max = std::max({dc_fluid, dc_solid, dc_light});
  const auto light = [&](Index k) {
    return p.kind[k] == ParticleKind::Fluid &&
           world_.materials[p.material[k]].density < heaviest_fluid_;
  };
  const double e = settings_.restitution;
  std::vector<Vec3>& new_velocity = buffer_;
  new_velocity = p.velocity;
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    if (!moves_freely(p.kind[i])) continue;
    const double mi = world_.materials[p.material[i]].density;
    Vec3 u = p.velocity[i];
    for (const Index* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
      const Index j = *jp;
      const Vec3 r = world_.domain.displacement(p.position[i], p.position[j]);
      const double dist = r.norm();
      if (dist >= dc_max || dist <= 0.0) continue;
      const bool light_pair = light(i) && light(j);
      const double dc = p.kind[j] == ParticleKind::Solid ? dc_solid
                        : light_pair                     ? dc_light
                                                         : dc_fluid;
      if (dist >= dc) continue;
      const Vec3 nrm = r / dist;
      const double approach = (u - p.velocity[j]).dot(nrm);
      if (approach <= 0.0) continue;
      if (moves_freely(p.kind[j])) {
        const double mj = world_.materials[p.material[j]].density;
        u -= (1.0 + e) * mj / (mi + mj) * approach * nrm;
      } else {
        u -= (1.0 + e) * approach * nrm;
      }
    }
    new_velocity[i] = u;
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!moves_freely(p.kind[i])) continue;
    p.velocity[i] = new_velocity[i];
  }
  if (settings_.wall_push_out) push_out_of_walls(dc_fluid);
}

// collision.wall_push_out: each fluid particle closer than dc to wall or tool particles moves
// out by the largest overlap, along the sum of the overlapping pairs' directions (a corner's two
// walls push it out diagonally); walls do not move.
void ParticleCollision::push_out_of_walls(double dc) {
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  std::vector<Vec3>& shift = buffer_;
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    shift[i].setZero();
    if (!moves_freely(p.kind[i])) continue;
    Vec3 away = Vec3::Zero();
    double overlap = 0.0;
    for (const Index* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
      const Index j = *jp;
      if (p.kind[j] != ParticleKind::Wall) continue;
      const Vec3 r = world_.domain.displacement(p.position[j], p.position[i]);  // j to i
      const double dist = r.norm();
      if (dist >= dc || dist <= 0.0) continue;
      away += (dc - dist) / dist * r;
      overlap = std::max(overlap, dc - dist);
    }
    const double length = away.norm();
    if (length > 0.0) shift[i] = (overlap / length) * away;
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) p.position[i] += shift[i];
}

}  // namespace mps
