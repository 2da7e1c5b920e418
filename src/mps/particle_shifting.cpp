#include "mps_sim/mps/particle_shifting.hpp"

#include <Eigen/Eigenvalues>
#include <cmath>

#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/sim/world.hpp"

namespace mps {

namespace {

bool shifts(const Particles& p, Index i) {
  return moves_freely(p.kind[i]);
}

// Neighbours that carry i's fields: particles of the same fluid.
bool same_fluid(const Particles& p, Index i, Index j) {
  return moves_freely(p.kind[j]) && p.material[j] == p.material[i];
}

// The particle is on the free surface or has a surface neighbour of its fluid within re.
bool near_surface(const World& world, const NeighborSearch& nb, Index i, double re) {
  const auto& p = world.particles;
  if (p.on_surface[i]) return true;
  for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
    const Index j = *jp;
    if (!p.on_surface[j] || !same_fluid(p, i, j)) continue;
    if (world.domain.displacement(p.position[i], p.position[j]).squaredNorm() < re * re) {
      return true;
    }
  }
  return false;
}

// grad C_i / (d / n0) = sum_j 2 r_ij / |r_ij|^2 w(r_ij) over every neighbour but dummies (walls
// and tools count: the fluid is kept off them as off any denser region).
Vec3 concentration_gradient_sum(const World& world, const NeighborSearch& nb, Index i, double re) {
  const auto& p = world.particles;
  Vec3 g = Vec3::Zero();
  for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
    const Index j = *jp;
    if (p.kind[j] == ParticleKind::Dummy) continue;
    const Vec3 r = world.domain.displacement(p.position[i], p.position[j]);
    const double r2 = r.squaredNorm();
    const double w = weight(std::sqrt(r2), re);
    if (w > 0.0) g += 2.0 * w / r2 * r;
  }
  return g;
}

}  // namespace

void ParticleShifting::shift(World& world, const NeighborSearch& neighbors) {
  if (!settings_.enabled()) return;
  auto& p = world.particles;
  compute_shifts(world, neighbors);
  compute_taylor_directions(world, neighbors);
  taylor_step(world, neighbors, p.velocity, vector_delta_);
  for (const auto& name : settings_.fields) {
    if (p.has_field(name)) taylor_step(world, neighbors, p.scalar_field(name), scalar_delta_);
  }
  const auto n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) p.position[i] += shift_[i];
}

// dr_i = -A l0^2 grad C_i (Lind et al. 2012, Eq. 19), tangential on and next to the surface
// (dr <- (I - n n^T) dr), at most max_shift l0.
void ParticleShifting::compute_shifts(const World& world, const NeighborSearch& neighbors) {
  const auto& p = world.particles;
  const auto n = static_cast<Index>(p.size());
  const double l0 = world.spacing;
  const double re = world.re_gradient();
  const double coefficient = world.dimension() / world.reference.n0_gradient;  // d / n0
  const double diffusion = settings_.coefficient * l0 * l0;
  const double cap = settings_.max_shift * l0;
  shift_.resize(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    shift_[i].setZero();
    if (!shifts(p, i)) continue;
    const Vec3 grad_c = coefficient * concentration_gradient_sum(world, neighbors, i, re);
    Vec3 dr = -diffusion * grad_c;
    const double g = grad_c.norm();
    if (settings_.free_surface && g > 0.0 && near_surface(world, neighbors, i, re)) {
      const Vec3 normal = grad_c / g;
      dr -= normal.dot(dr) * normal;
    }
    const double len = dr.norm();
    shift_[i] = len > cap ? Vec3(dr * (cap / len)) : dr;
  }
}

// v_i = M_i^-1 dr_i with the renormalisation M_i = sum_j w r r^T / |r|^2 over i's fluid, so
// that dr . grad phi is exact for a linear phi whatever the arrangement (Khayyer & Gotoh 2011).
// Where M_i is ill-conditioned (a few neighbours, all in a plane) the plain MPS gradient
// (Eq. 19, d / n0) is used: v_i = d / n0 dr_i.
void ParticleShifting::compute_taylor_directions(const World& world,
                                                 const NeighborSearch& neighbors) {
  const auto& p = world.particles;
  const auto n = static_cast<Index>(p.size());
  const double re = world.re_gradient();
  const int d = world.dimension();
  const double plain = d / world.reference.n0_gradient;
  direction_.resize(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    direction_[i].setZero();
    if (shift_[i].squaredNorm() == 0.0) continue;
    Eigen::Matrix3d m = Eigen::Matrix3d::Zero();
    for (const Index* jp = neighbors.begin(i); jp != neighbors.end(i); ++jp) {
      const Index j = *jp;
      if (!same_fluid(p, i, j)) continue;
      const Vec3 r = world.domain.displacement(p.position[i], p.position[j]);
      const double r2 = r.squaredNorm();
      const double w = weight(std::sqrt(r2), re);
      if (w > 0.0) m += w / r2 * r * r.transpose();
    }
    if (d == 2) m(2, 2) = 0.5 * m.trace();  // 2D: z plays no part (r_z = 0)
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(m, Eigen::EigenvaluesOnly);
    const auto& ev = eig.eigenvalues();  // ascending
    const bool well_posed = ev(2) > 0.0 && ev(0) > 0.2 * ev(2);
    direction_[i] = well_posed ? Vec3(m.inverse() * shift_[i]) : Vec3(plain * shift_[i]);
  }
}

// phi_i' = phi_i + dr_i . grad phi_i (Lind et al. 2012, Eq. 21), every gradient taken before
// any particle or value changes.
template <typename T>
void ParticleShifting::taylor_step(const World& world, const NeighborSearch& neighbors,
                                   std::vector<T>& phi, std::vector<T>& delta) const {
  const auto& p = world.particles;
  const auto n = static_cast<Index>(p.size());
  const double re = world.re_gradient();
  delta.resize(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    T sum = phi[i] - phi[i];
    const Vec3& v = direction_[i];
    if (v.squaredNorm() > 0.0) {
      for (const Index* jp = neighbors.begin(i); jp != neighbors.end(i); ++jp) {
        const Index j = *jp;
        if (!same_fluid(p, i, j)) continue;
        const Vec3 r = world.domain.displacement(p.position[i], p.position[j]);
        const double r2 = r.squaredNorm();
        const double w = weight(std::sqrt(r2), re);
        if (w > 0.0) sum += (phi[j] - phi[i]) * (w * r.dot(v) / r2);
      }
    }
    delta[i] = sum;
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) phi[i] += delta[i];
}

}  // namespace mps
