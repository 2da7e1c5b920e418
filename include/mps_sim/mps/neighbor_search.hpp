#pragma once
// Uniform cell grid neighbour search, rebuilt when the lists go stale.
// Produces compressed neighbour lists (CSR) of the pairs within the search radius (the largest
// kernel radius plus a skin), reused by every phase of a step; each phase filters by its own
// radius. Each list holds the pairs within a shorter inner radius first, so that the phases of the
// short radius (number density, gradient: 2.1 l0) visit only those, not the whole list of the
// Laplacian's 3.1 l0 (about a third of it in 3D). Particles that need no list of their own (a
// mask: dummies, walls no fluid can reach) get an empty one but are still found as neighbours.
#include <array>
#include <cstdint>
#include <vector>

#include "mps_sim/core/domain.hpp"
#include "mps_sim/core/types.hpp"

namespace mps {

class NeighborSearch {
 public:
  struct Radii {
    double search = 0.0;  // lists hold every j != i with |r_ij| < search
    double inner = 0.0;   // ... those with |r_ij| < inner first (0: no inner part)
    // The lists stay valid for pairs within search - margin (inner - margin) while no particle
    // moves margin / 2: end(i, re) serves radii up to those.
    double margin = 0.0;
  };
  // Builds the lists; listed[i] == 0 gives particle i an empty list (null: every particle is
  // listed). OpenMP over particles.
  void build(const std::vector<Vec3>& position, const Domain& domain, const Radii& radii,
             const std::vector<char>* listed = nullptr);
  void build(const std::vector<Vec3>& position, const Domain& domain, double radius) {
    build(position, domain, Radii{radius, 0.0, 0.0});
  }

  // A permutation that sorts particles by cell (for memory locality); valid after build().
  const std::vector<Index>& cell_order() const { return cell_order_; }

  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  const Index* begin(Index i) const { return indices_.data() + offsets_[i]; }
  const Index* end(Index i) const { return indices_.data() + offsets_[i + 1]; }
  // The end of the part of i's list that holds every pair within re: the inner part when re is
  // within its reach, else the whole list.
  const Index* end(Index i, double re) const {
    return re <= inner_reach_ * (1.0 + 1e-12) ? inner_end(i) : end(i);
  }
  // Where i's inner part ends (the whole list when it has none).
  const Index* inner_end(Index i) const { return indices_.data() + inner_end_[i]; }
  std::size_t count(Index i) const { return offsets_[i + 1] - offsets_[i]; }
  std::size_t total_pairs() const { return indices_.size(); }
  double radius() const { return radius_; }
  double inner_radius() const { return inner_radius_; }

 private:
  Index cell_of(const Vec3& x) const;
  template <typename Visit>
  void for_each_candidate(Index i, Visit&& visit) const;

  const Domain* domain_ = nullptr;
  double radius_ = 0.0;
  double inner_radius_ = 0.0;
  double inner_reach_ = -1.0;  // end(i, re) takes the inner part for re up to this
  Vec3 cell_size_ = Vec3::Zero();
  std::array<Index, 3> cells_{1, 1, 1};
  Vec3 origin_ = Vec3::Zero();
  std::vector<Index> cell_start_;  // size ncell + 1, into cell_order_
  std::vector<Index> cell_order_;  // particle indices sorted by cell
  std::vector<Index> particle_cell_;
  std::vector<std::size_t> offsets_;
  std::vector<std::size_t> inner_end_;  // per particle: where its inner part ends
  std::vector<Index> indices_;
  std::vector<Index> counts_;
  std::vector<std::vector<Index>> thread_buffers_, outer_buffers_;
};

}  // namespace mps
