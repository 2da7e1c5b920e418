#include "mps_sim/mps/particle_shifting.hpp"

#include <cmath>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/mps/renormalisation.hpp"

namespace mps {

namespace {

bool shifts(const Particles& p, Index i) {
  return moves_freely(p.kind[i]);
}

// Neighbours that carry i's fields: particles of the same fluid.
bool same_fluid(const Particles& p, Index i, Index j) {
  return moves_freely(p.kind[j]) && p.material[j] == p.material[i];
}

// Calls f(j, r_ij, |r_ij|^2, w(r_ij)) for every neighbour j of i's fluid within re.
template <typename F>
void for_each_same_fluid_neighbor(const World& world, const NeighborSearch& nb, Index i, double re,
                                  F&& f) {
  const auto& p = world.particles;
  for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
    const Index j = *jp;
    if (!same_fluid(p, i, j)) continue;
    const Vec3 r = world.domain.displacement(p.position[i], p.position[j]);
    const double r2 = r.squaredNorm();
    const double w = weight(std::sqrt(r2), re);
    if (w > 0.0) f(j, r, r2, w);
  }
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
  carried_.clear();  // keeps its capacity: no allocation after the first step
  for (const auto& name : settings_.fields) {
    if (p.has_field(name)) carried_.push_back(&p.scalar_field(name));
  }
  taylor_step(world, neighbors);
  const auto n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) p.position[i] += shift_[i];
}

// dr_i = -A l0^2 grad C_i (Lind et al. 2012), tangential on and next to the surface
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
    for_each_same_fluid_neighbor(
        world, neighbors, i, re,
        [&](Index, const Vec3& r, double r2, double w) { add_to_renormalisation(m, r, r2, w); });
    Eigen::Matrix3d inverse;
    const bool well_posed = invert_renormalisation(m, d, inverse);
    direction_[i] = well_posed ? Vec3(inverse * shift_[i]) : Vec3(plain * shift_[i]);
  }
}

// phi_i' = phi_i + dr_i . grad phi_i (Lind et al. 2012) for the velocity and every
// carried field in one pass over the neighbours: dr_i . grad phi_i = sum_j (phi_j - phi_i) c_ij,
// c_ij = w_ij (r_ij . v_i) / |r_ij|^2. Every gradient is taken before any value changes.
void ParticleShifting::taylor_step(World& world, const NeighborSearch& neighbors) {
  auto& p = world.particles;
  const auto n = static_cast<Index>(p.size());
  const auto k = carried_.size();
  const double re = world.re_gradient();
  vector_delta_.resize(n);
  scalar_delta_.resize(n * k);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    Vec3 du = Vec3::Zero();
    double* dphi = scalar_delta_.data() + static_cast<std::size_t>(i) * k;
    for (std::size_t f = 0; f < k; ++f) dphi[f] = 0.0;
    const Vec3& v = direction_[i];
    if (v.squaredNorm() > 0.0) {
      for_each_same_fluid_neighbor(world, neighbors, i, re,
                                   [&](Index j, const Vec3& r, double r2, double w) {
                                     const double c = w * r.dot(v) / r2;
                                     du += (p.velocity[j] - p.velocity[i]) * c;
                                     for (std::size_t f = 0; f < k; ++f)
                                       dphi[f] += ((*carried_[f])[j] - (*carried_[f])[i]) * c;
                                   });
    }
    vector_delta_[i] = du;
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    p.velocity[i] += vector_delta_[i];
    for (std::size_t f = 0; f < k; ++f) (*carried_[f])[i] += scalar_delta_[i * k + f];
  }
}

}  // namespace mps
