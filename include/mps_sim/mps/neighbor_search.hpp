#pragma once
// Uniform cell grid neighbour search (cell size >= search radius). The pairs among particles
// that never move (fixed walls, dummies) can be kept from one build to the next.
// Produces compressed neighbour lists (CSR) within radius + skin, reused by every phase of a step;
// each phase filters by its own radius (number density, gradient, Laplacian).
#include <array>
#include <cstdint>
#include <vector>

#include "mps_sim/core/domain.hpp"
#include "mps_sim/core/types.hpp"

namespace mps {

class NeighborSearch {
 public:
  // Builds lists of all j != i with |r_ij| < radius. OpenMP over particles.
  void build(const std::vector<Vec3>& position, const Domain& domain, double radius);

  // The same lists, for particles of which those with fixed[i] != 0 never move (fixed walls and
  // their dummies): the pairs among them are searched once and kept, and a rebuild searches only
  // the pairs with a moving particle, merged into each list in build()'s own order (lists, and so
  // every sum over them, are identical to build()'s). The kept pairs are searched again whenever a
  // fixed particle's position, flag or grid cell differs from when they were searched.
  void build(const std::vector<Vec3>& position, const Domain& domain, double radius,
             const std::vector<std::uint8_t>& fixed);

  // Follows particles.permute(cell_order()) in the kept fixed pairs, so that sorting the storage
  // by cell does not search them again (the sort is stable: a list's order within a cell holds).
  void follow_cell_order();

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
  // Calls visit(j, stencil) for every j binned (cell_start, order) in the cells around i's that
  // can hold a particle within the radius; stencil (0..26) numbers the cell in visiting order.
  template <typename Visit>
  void for_each_candidate(Index i, const Vec3& x, const std::vector<Index>& cell_start,
                          const std::vector<Index>& order, Visit&& visit) const;
  // Lists of particles 0..n-1 into (offsets, items): list(i, buffer) appends i's items.
  template <typename Item, typename List>
  void fill_lists(Index n, std::vector<std::size_t>& offsets, std::vector<Item>& items,
                  std::vector<std::vector<Item>>& buffers, List&& list);
  bool fixed_pairs_valid(const std::vector<Vec3>& position,
                         const std::vector<std::uint8_t>& fixed) const;
  void search_fixed_pairs(const std::vector<Vec3>& position,
                          const std::vector<std::uint8_t>& fixed);
  void bin_moving(const std::vector<std::uint8_t>& fixed);
  std::array<Index, 3> cell_coordinates(Index cell) const;

  // A pair of fixed particles: the neighbour and the stencil cell build() finds it in.
  struct FixedPair {
    Index j;
    int stencil;
  };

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

  // The kept pairs among fixed particles, and what they were searched with.
  std::vector<std::size_t> fixed_offsets_;
  std::vector<FixedPair> fixed_pairs_;
  std::vector<std::vector<FixedPair>> fixed_buffers_;
  std::vector<std::uint8_t> fixed_flag_;
  std::vector<Vec3> fixed_position_;
  std::vector<std::array<Index, 3>> fixed_cell_;
  double fixed_radius_ = 0.0;
  const Domain* fixed_domain_ = nullptr;
  std::array<Index, 3> fixed_cells_{0, 0, 0};
  // The moving particles alone, binned in the same cells.
  std::vector<Index> moving_start_;
  std::vector<Index> moving_order_;
  // follow_cell_order()'s gathered copies (swapped in, so that it allocates only once).
  std::vector<Index> new_index_;
  std::vector<std::size_t> gathered_offsets_;
  std::vector<FixedPair> gathered_pairs_;
  std::vector<std::uint8_t> gathered_flag_;
  std::vector<Vec3> gathered_position_;
  std::vector<std::array<Index, 3>> gathered_cell_;
};

}  // namespace mps
