#include "mps_sim/mps/wall_surface.hpp"

#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/mps/neighbor_search.hpp"

namespace mps {

void add_wall_surface_normals(World& world, const std::vector<char>& walls) {
  auto& p = world.particles;
  auto& normal = p.add_vector_field(kWallSurfaceNormal);  // zero everywhere
  const auto& depth = p.scalar_field(kWallDistance);
  const auto n = static_cast<Index>(p.size());
  const double re = world.re_number_density();
  const auto fixed_wall = [&](Index j) {  // its wall and dummy particles
    return world.materials[p.material[j]].behaviour == Behaviour::FixedWall;
  };
  NeighborSearch nb;
  nb.build(p.position, world.domain, re);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::Wall || !walls[p.material[i]]) continue;
    if (!(depth[i] < world.spacing)) continue;
    Vec3 into = Vec3::Zero();
    for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
      if (!fixed_wall(*jp)) continue;
      const Vec3 x = world.domain.displacement(p.position[i], p.position[*jp]);  // x_j - x_i
      const double r = x.norm();
      if (r > 0.0 && r < re) into += weight(r, re) * x / r;
    }
    if (into.squaredNorm() > 0.0) normal[i] = into.normalized();
  }
}

}  // namespace mps
