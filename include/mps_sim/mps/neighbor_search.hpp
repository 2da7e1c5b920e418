#pragma once
// Uniform cell grid neighbour search (cell size >= search radius), rebuilt each step.
// Produces compressed neighbour lists (CSR) within radius + skin, reused by every phase of a step;
// each phase filters by its own radius (number density, gradient, Laplacian).
#include <array>
#include <vector>

#include "mps_sim/core/domain.hpp"
#include "mps_sim/core/types.hpp"

namespace mps {

class NeighborSearch {
 public:
  // Builds lists of all j != i with |r_ij| < radius. OpenMP over particles.
  void build(const std::vector<Vec3>& position, const Domain& domain, double radius);

  // Sorts the particles into build()'s cells without searching: cell_order() is then valid, the
  // lists are not (until the next build()).
  void bin(const std::vector<Vec3>& position, const Domain& domain, double radius);

  // A permutation that sorts particles by cell (for memory locality); valid after bin() or build().
  const std::vector<Index>& cell_order() const { return cell_order_; }

  std::size_t size() const { return offsets_.empty() ? 0 : offsets_.size() - 1; }
  const Index* begin(Index i) const { return indices_.data() + offsets_[i]; }
  const Index* end(Index i) const { return indices_.data() + offsets_[i + 1]; }
  std::size_t count(Index i) const { return offsets_[i + 1] - offsets_[i]; }
  // Where i's list starts in the concatenation of all lists (for data stored per pair).
  std::size_t first(Index i) const { return offsets_[i]; }
  std::size_t total_pairs() const { return indices_.size(); }
  double radius() const { return radius_; }

 private:
  Index cell_of(const Vec3& x) const;
  template <typename Visit>
  void for_each_candidate(Index i, const Vec3& x, Visit&& visit) const;

  const Domain* domain_ = nullptr;
  double radius_ = 0.0;
  Vec3 cell_size_ = Vec3::Zero();
  std::array<Index, 3> cells_{1, 1, 1};
  Vec3 origin_ = Vec3::Zero();
  std::vector<Index> cell_start_;  // size ncell + 1, into cell_order_
  std::vector<Index> cell_order_;  // particle indices sorted by cell
  std::vector<Index> particle_cell_;
  std::vector<std::size_t> offsets_;
  std::vector<Index> indices_;
  std::vector<Index> counts_;
  std::vector<std::vector<Index>> thread_buffers_;
};

}  // namespace mps
