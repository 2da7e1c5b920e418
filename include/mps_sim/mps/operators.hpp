#pragma once
// The MPS discrete operators (Eq. 18-21), evaluated at one particle from the step's neighbour list.
// Each takes the field to differentiate and, optionally, a predicate choosing which neighbours j
// count (for example: no dummy particles in the pressure gradient).
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/mps/neighbor_search.hpp"

namespace mps {

struct AllNeighbors {
  bool operator()(Index) const { return true; }
};

class MpsOperators {
 public:
  MpsOperators(const World& world, const NeighborSearch& neighbors)
      : world_(world), nb_(neighbors), d_(world.dimension()) {}

  const NeighborSearch& neighbors() const { return nb_; }
  const World& world() const { return world_; }

  // Eq. 18: n_i = sum_j w(r_ij), with radius re.
  double number_density(Index i, double re) const {
    const auto& x = world_.particles.position;
    double n = 0.0;
    for (const Index* j = nb_.begin(i); j != nb_.end(i); ++j) {
      n += weight(world_.domain.displacement(x[i], x[*j]).norm(), re);
    }
    return n;
  }

  // Eq. 19: <grad phi>_i = d/n0 sum_j (phi_j - phi_ref) r_ij / |r_ij|^2 w(r_ij).
  // phi_ref = phi_i gives the chapter's form; phi_ref = min_j phi_j gives the common stabilised
  // form.
  template <typename Pred = AllNeighbors>
  Vec3 gradient(Index i, const std::vector<double>& phi, double phi_ref, Pred use = {}) const {
    const auto& x = world_.particles.position;
    const double re = world_.re_gradient();
    Vec3 g = Vec3::Zero();
    for (const Index* jp = nb_.begin(i); jp != nb_.end(i); ++jp) {
      const Index j = *jp;
      if (!use(j)) continue;
      const Vec3 r = world_.domain.displacement(x[i], x[j]);
      const double r2 = r.squaredNorm();
      const double w = weight(std::sqrt(r2), re);
      if (w > 0.0) g += (phi[j] - phi_ref) / r2 * w * r;
    }
    return g * gradient_coefficient();
  }

  // Eq. 20: <div u>_i = d/n0 sum_j (u_j - u_i).r_ij / |r_ij|^2 w(r_ij).
  template <typename Pred = AllNeighbors>
  double divergence(Index i, const std::vector<Vec3>& u, Pred use = {}) const {
    const auto& x = world_.particles.position;
    const double re = world_.re_gradient();
    double div = 0.0;
    for (const Index* jp = nb_.begin(i); jp != nb_.end(i); ++jp) {
      const Index j = *jp;
      if (!use(j)) continue;
      const Vec3 r = world_.domain.displacement(x[i], x[j]);
      const double r2 = r.squaredNorm();
      const double w = weight(std::sqrt(r2), re);
      if (w > 0.0) div += (u[j] - u[i]).dot(r) / r2 * w;
    }
    return div * gradient_coefficient();
  }

  // Eq. 21: <lap phi>_i = 2d/(lambda n0) sum_j (phi_j - phi_i) w(r_ij). Works for scalars and
  // vectors.
  template <typename T, typename Pred = AllNeighbors>
  T laplacian(Index i, const std::vector<T>& phi, Pred use = {}) const {
    const auto& x = world_.particles.position;
    const double re = world_.re_laplacian();
    T sum = phi[i] - phi[i];
    for (const Index* jp = nb_.begin(i); jp != nb_.end(i); ++jp) {
      const Index j = *jp;
      if (!use(j)) continue;
      const double w = weight(world_.domain.displacement(x[i], x[j]).norm(), re);
      if (w > 0.0) sum += (phi[j] - phi[i]) * w;
    }
    return sum * laplacian_coefficient();
  }

  // The pair term of the symmetric (momentum-conserving) form of the MPS pressure gradient,
  // (p_i + p_j) r_ij w(r_ij) / |r_ij|^2 with r_ij = x_j - x_i (zero beyond the gradient radius).
  // Times gradient_coefficient() and a particle volume it is the pressure force of i on j, and
  // minus that of j on i: antisymmetric pair by pair, summed over a body's surface it is p n.
  Vec3 pressure_pair_term(Index i, Index j) const {
    const auto& x = world_.particles.position;
    const auto& p = world_.particles.pressure;
    const Vec3 r = world_.domain.displacement(x[i], x[j]);
    const double r2 = r.squaredNorm();
    const double w = weight(std::sqrt(r2), world_.re_gradient());
    if (w <= 0.0) return Vec3::Zero();
    return (p[i] + p[j]) * w / r2 * r;
  }

  // d / n0 of Eq. 19.
  double gradient_coefficient() const { return d_ / world_.reference.n0_gradient; }

  // 2d / (lambda n0) of Eq. 21.
  double laplacian_coefficient() const {
    return 2.0 * d_ / (world_.reference.lambda * world_.reference.n0_laplacian);
  }

 private:
  const World& world_;
  const NeighborSearch& nb_;
  const int d_;
};

}  // namespace mps
