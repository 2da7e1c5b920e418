#include "mps_sim/effects/vessel_lining.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/mps/kernel.hpp"

namespace mps {

VesselLining::VesselLining(World& world, Index blood, Index wall, std::vector<Index> closed_by)
    : blood_(blood), wall_(wall), closed_by_(std::move(closed_by)) {
  auto& p = world.particles;
  const auto& X = p.vector_field(kInitialPosition);
  auto& normal = p.add_vector_field(kNormal);
  const auto n = static_cast<Index>(p.size());
  const double re = world.re_number_density();
  std::vector<char> encloses(world.materials.size(), 0);
  encloses[wall_] = 1;
  for (const Index m : closed_by_) encloses[m] = 1;
  NeighborSearch nb;
  nb.build(X, world.domain, re);
  for (Index i = 0; i < n; ++i) {
    normal[i] = Vec3::Zero();
    if (!encloses[p.material[i]] || p.kind[i] == ParticleKind::Dummy) continue;
    for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
      if (p.material[*jp] != blood_) continue;
      const Vec3 x = world.domain.displacement(X[*jp], X[i]);  // X_i - X_b
      const double r = x.norm();
      if (r > 0.0) normal[i] += weight(r, re) * x / r;
    }
    if (normal[i].squaredNorm() > 0.0) normal[i].normalize();
  }
}

void VesselLining::area_vectors(const World& w, const NeighborSearch& nb, double max_damage,
                                std::vector<Vec3>& area) const {
  const auto& p = w.particles;
  const auto& X = p.vector_field(kInitialPosition);
  const auto& N = p.vector_field(kNormal);
  const auto n = static_cast<Index>(p.size());
  const double re = w.re_number_density();
  const bool flat = w.dimension() == 2;
  const std::vector<double>* damage =
      p.has_field(Elasticity::kDamage) ? &p.scalar_field(Elasticity::kDamage) : nullptr;
  area.assign(n, Vec3::Zero());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (N[i].squaredNorm() == 0.0) continue;
    if (damage && (*damage)[i] > max_damage) continue;
    if (p.kind[i] != ParticleKind::Solid) {  // a fixed wall closing the lumen: never deforms
      area[i] = N[i];
      continue;
    }
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero(), b = Eigen::Matrix3d::Zero();
    // The whole list: a reference neighbour may have moved beyond re.
    for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
      const Index j = *jp;
      if (j == i || p.material[j] != wall_) continue;
      const Vec3 x0 = w.domain.displacement(X[i], X[j]);
      const double r0 = x0.norm();
      if (!(r0 < re) || r0 == 0.0) continue;  // reference neighbours only
      const double wt = weight(r0, re);
      a += wt * w.domain.displacement(p.position[i], p.position[j]) * x0.transpose();
      b += wt * x0 * x0.transpose();
    }
    if (flat) a(2, 2) = b(2, 2) = 1.0;
    Vec3 s = N[i];
    const Eigen::FullPivLU<Eigen::Matrix3d> lu_b(b);
    if (lu_b.isInvertible()) {
      const Eigen::Matrix3d f = a * lu_b.inverse();
      const double j = f.determinant();
      if (j > 0.0 && std::isfinite(j)) {
        const Vec3 t = j * f.inverse().transpose() * N[i];  // Nanson: n da = J F^-T N dA
        if (t.allFinite()) s = t;
      }
    }
    area[i] = s;
  }
}

}  // namespace mps
