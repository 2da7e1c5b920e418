#include "mps_sim/mps/neighbor_search.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mps {

Index NeighborSearch::cell_of(const Vec3& x) const {
  Index c[3] = {0, 0, 0};
  for (int a = 0; a < domain_->dimension; ++a) {
    const auto k = static_cast<Index>(std::floor((x[a] - origin_[a]) / cell_size_[a]));
    c[a] = std::clamp<Index>(k, 0, cells_[a] - 1);
  }
  return (c[2] * cells_[1] + c[1]) * cells_[0] + c[0];
}

std::array<Index, 3> NeighborSearch::cell_coordinates(Index cell) const {
  return {cell % cells_[0], (cell / cells_[0]) % cells_[1], cell / (cells_[0] * cells_[1])};
}

template <typename Visit>
void NeighborSearch::for_each_candidate(Index i, const Vec3& x,
                                        const std::vector<Index>& cell_start,
                                        const std::vector<Index>& order, Visit&& visit) const {
  const Index ci = particle_cell_[i];
  const Index cx = ci % cells_[0];
  const Index cy = (ci / cells_[0]) % cells_[1];
  const Index cz = ci / (cells_[0] * cells_[1]);
  const Index c[3] = {cx, cy, cz};
  const int reach[3] = {cells_[0] > 1 ? 1 : 0, cells_[1] > 1 ? 1 : 0, cells_[2] > 1 ? 1 : 0};
  // gap2[a][1 + d]: the squared distance from x to the neighbour cell at offset d along axis a
  // (0 for its own cell, and on periodic axes, which are not pruned). A cell whose gaps add up to
  // the squared radius or more holds no particle within the radius and is skipped; the cell is
  // widened by a hair, so that a particle binned across a face by rounding is never skipped.
  double gap2[3][3] = {};
  for (int a = 0; a < 3; ++a) {
    if (reach[a] == 0 || domain_->periodic[a]) continue;
    const double lo = origin_[a] + c[a] * cell_size_[a];
    const double margin = 1e-9 * cell_size_[a];
    const double below = std::max(0.0, x[a] - lo - margin);
    const double above = std::max(0.0, lo + cell_size_[a] - x[a] - margin);
    gap2[a][0] = below * below;
    gap2[a][2] = above * above;
  }
  const double r2 = radius_ * radius_;
  for (int dz = -reach[2]; dz <= reach[2]; ++dz) {
    for (int dy = -reach[1]; dy <= reach[1]; ++dy) {
      for (int dx = -reach[0]; dx <= reach[0]; ++dx) {
        if (gap2[0][1 + dx] + gap2[1][1 + dy] + gap2[2][1 + dz] >= r2) continue;
        Index k[3] = {c[0] + dx, c[1] + dy, c[2] + dz};
        bool inside = true;
        for (int a = 0; a < 3; ++a) {
          if (k[a] >= 0 && k[a] < cells_[a]) continue;
          if (domain_->periodic[a] && a < domain_->dimension) {
            k[a] = (k[a] + cells_[a]) % cells_[a];
          } else {
            inside = false;
          }
        }
        if (!inside) continue;
        const Index cell = (k[2] * cells_[1] + k[1]) * cells_[0] + k[0];
        const int stencil = ((dz + 1) * 3 + (dy + 1)) * 3 + (dx + 1);
        for (Index s = cell_start[cell]; s < cell_start[cell + 1]; ++s) visit(order[s], stencil);
      }
    }
  }
}

namespace {
// v = n copies of value. std::vector::assign reallocates to exactly n whenever n exceeds the
// capacity, so a grid that grows by a few cells at each rebuild (a spreading flow, grips pulled
// apart) would allocate at each; resize grows the storage geometrically.
template <typename T>
void assign_growing(std::vector<T>& v, std::size_t n, T value) {
  v.resize(n);
  std::fill(v.begin(), v.end(), value);
}
}  // namespace

void NeighborSearch::bin(const std::vector<Vec3>& position, const Domain& domain, double radius) {
  if (radius <= 0.0) throw std::invalid_argument("NeighborSearch: radius must be positive");
  domain_ = &domain;
  radius_ = radius;
  const auto n = static_cast<Index>(position.size());

  // Grid bounds: the particles' bounding box (non-periodic axes) or the domain (periodic axes).
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  if (n > 0) {
    lo = hi = position[0];
    for (const auto& x : position) {
      lo = lo.cwiseMin(x);
      hi = hi.cwiseMax(x);
    }
  }
  // Per-axis cells of at least the radius; periodic axes are tiled exactly by whole cells.
  for (int a = 0; a < 3; ++a) {
    cell_size_[a] = radius;
    origin_[a] = 0.0;
    cells_[a] = 1;
    if (a >= domain.dimension) continue;
    if (domain.periodic[a]) {
      const auto k = static_cast<Index>(std::floor(domain.length(a) / radius));
      // At least 3 cells, so the 3-cell stencil never visits one cell twice.
      if (k < 3) throw std::invalid_argument("periodic length must be at least 3 search radii");
      cells_[a] = k;
      cell_size_[a] = domain.length(a) / k;
      origin_[a] = domain.min[a];
    } else {
      origin_[a] = lo[a];
      cells_[a] = static_cast<Index>(std::floor((hi[a] - lo[a]) / radius)) + 1;
    }
  }
  const std::size_t ncell = static_cast<std::size_t>(cells_[0]) * cells_[1] * cells_[2];

  // Counting sort of particles by cell.
  particle_cell_.resize(n);
  assign_growing(cell_start_, ncell + 1, Index{0});
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) particle_cell_[i] = cell_of(position[i]);
  for (Index i = 0; i < n; ++i) ++cell_start_[particle_cell_[i] + 1];
  for (std::size_t c = 0; c < ncell; ++c) cell_start_[c + 1] += cell_start_[c];
  cell_order_.resize(n);
  {
    std::vector<Index>& fill = counts_;
    fill.resize(ncell);
    std::copy(cell_start_.begin(), cell_start_.end() - 1, fill.begin());
    for (Index i = 0; i < n; ++i) cell_order_[fill[particle_cell_[i]]++] = i;
  }
}

template <typename Item, typename List>
void NeighborSearch::fill_lists(Index n, std::vector<std::size_t>& offsets,
                                std::vector<Item>& items, std::vector<std::vector<Item>>& buffers,
                                List&& list) {
  // One pass: each thread lists a contiguous range of particles into its own buffer, then the
  // buffers are concatenated in particle order (no second search for counting).
  assign_growing(counts_, static_cast<std::size_t>(n), Index{0});
  offsets.resize(n + 1);
#pragma omp parallel
  {
    const int nt = omp_get_num_threads();
    const int tid = omp_get_thread_num();
#pragma omp single
    buffers.resize(nt);
    auto& local = buffers[tid];
    local.clear();
    const Index i0 = static_cast<Index>(std::int64_t(n) * tid / nt);
    const Index i1 = static_cast<Index>(std::int64_t(n) * (tid + 1) / nt);
    for (Index i = i0; i < i1; ++i) {
      const std::size_t before = local.size();
      list(i, local);
      counts_[i] = static_cast<Index>(local.size() - before);
    }
#pragma omp barrier
#pragma omp single
    {
      offsets[0] = 0;
      for (Index i = 0; i < n; ++i) offsets[i + 1] = offsets[i] + counts_[i];
      items.resize(offsets[n]);
    }
    std::copy(local.begin(), local.end(), items.begin() + offsets[i0]);
  }
}

void NeighborSearch::build(const std::vector<Vec3>& position, const Domain& domain, double radius) {
  bin(position, domain, radius);
  const double r2 = radius * radius;
  fill_lists(static_cast<Index>(position.size()), offsets_, indices_, thread_buffers_,
             [&](Index i, std::vector<Index>& list) {
               for_each_candidate(i, position[i], cell_start_, cell_order_, [&](Index j, int) {
                 if (j != i && domain.displacement(position[i], position[j]).squaredNorm() < r2) {
                   list.push_back(j);
                 }
               });
             });
}

void NeighborSearch::build(const std::vector<Vec3>& position, const Domain& domain, double radius,
                           const std::vector<std::uint8_t>& fixed) {
  if (fixed.size() != position.size()) {
    throw std::invalid_argument("NeighborSearch: one fixed flag per particle is needed");
  }
  bin(position, domain, radius);
  if (!fixed_pairs_valid(position, fixed)) search_fixed_pairs(position, fixed);
  bin_moving(fixed);
  const double r2 = radius * radius;
  fill_lists(static_cast<Index>(position.size()), offsets_, indices_, thread_buffers_,
             [&](Index i, std::vector<Index>& list) {
               const Vec3& x = position[i];
               if (!fixed[i]) {
                 for_each_candidate(i, x, cell_start_, cell_order_, [&](Index j, int) {
                   if (j != i && domain.displacement(x, position[j]).squaredNorm() < r2) {
                     list.push_back(j);
                   }
                 });
                 return;
               }
               // build()'s order: by stencil cell, then by index within a cell.
               const FixedPair* kept = fixed_pairs_.data() + fixed_offsets_[i];
               const FixedPair* const kept_end = fixed_pairs_.data() + fixed_offsets_[i + 1];
               for_each_candidate(i, x, moving_start_, moving_order_, [&](Index j, int stencil) {
                 if (domain.displacement(x, position[j]).squaredNorm() >= r2) return;
                 while (kept != kept_end &&
                        (kept->stencil < stencil || (kept->stencil == stencil && kept->j < j))) {
                   list.push_back((kept++)->j);
                 }
                 list.push_back(j);
               });
               for (; kept != kept_end; ++kept) list.push_back(kept->j);
             });
}

bool NeighborSearch::fixed_pairs_valid(const std::vector<Vec3>& position,
                                       const std::vector<std::uint8_t>& fixed) const {
  const auto n = static_cast<Index>(position.size());
  if (fixed_flag_.size() != position.size() || fixed_radius_ != radius_ ||
      fixed_domain_ != domain_) {
    return false;
  }
  for (int a = 0; a < 3; ++a) {
    if (domain_->periodic[a] && cells_[a] != fixed_cells_[a]) return false;
  }
  bool same = true;
#pragma omp parallel for reduction(&& : same)
  for (Index i = 0; i < n; ++i) {
    same = same && fixed[i] == fixed_flag_[i] &&
           (!fixed[i] || (position[i] == fixed_position_[i] &&
                          cell_coordinates(particle_cell_[i]) == fixed_cell_[i]));
  }
  return same;
}

void NeighborSearch::search_fixed_pairs(const std::vector<Vec3>& position,
                                        const std::vector<std::uint8_t>& fixed) {
  const auto n = static_cast<Index>(position.size());
  fixed_flag_ = fixed;
  fixed_position_ = position;
  fixed_cell_.resize(n);
  for (Index i = 0; i < n; ++i) fixed_cell_[i] = cell_coordinates(particle_cell_[i]);
  fixed_radius_ = radius_;
  fixed_domain_ = domain_;
  fixed_cells_ = cells_;
  const Domain& domain = *domain_;
  const double r2 = radius_ * radius_;
  fill_lists(
      n, fixed_offsets_, fixed_pairs_, fixed_buffers_, [&](Index i, std::vector<FixedPair>& list) {
        if (!fixed[i]) return;
        for_each_candidate(i, position[i], cell_start_, cell_order_, [&](Index j, int stencil) {
          if (j != i && fixed[j] &&
              domain.displacement(position[i], position[j]).squaredNorm() < r2) {
            list.push_back({j, stencil});
          }
        });
      });
}

void NeighborSearch::bin_moving(const std::vector<std::uint8_t>& fixed) {
  // The counting sort of bin(), over the moving particles only.
  const auto n = static_cast<Index>(fixed.size());
  const std::size_t ncell = cell_start_.size() - 1;
  assign_growing(moving_start_, ncell + 1, Index{0});
  for (Index i = 0; i < n; ++i) {
    if (!fixed[i]) ++moving_start_[particle_cell_[i] + 1];
  }
  for (std::size_t c = 0; c < ncell; ++c) moving_start_[c + 1] += moving_start_[c];
  moving_order_.resize(moving_start_[ncell]);
  std::vector<Index>& fill = counts_;
  fill.resize(ncell);
  std::copy(moving_start_.begin(), moving_start_.end() - 1, fill.begin());
  for (Index i = 0; i < n; ++i) {
    if (!fixed[i]) moving_order_[fill[particle_cell_[i]]++] = i;
  }
}

void NeighborSearch::follow_cell_order() {
  const auto n = static_cast<Index>(cell_order_.size());
  if (fixed_flag_.size() != cell_order_.size()) return;  // nothing kept to follow
  new_index_.resize(n);
  gathered_flag_.resize(n);
  gathered_position_.resize(n);
  gathered_cell_.resize(n);
  gathered_offsets_.resize(n + 1);
  gathered_pairs_.resize(fixed_pairs_.size());
  gathered_offsets_[0] = 0;
  for (Index k = 0; k < n; ++k) {
    const Index old = cell_order_[k];
    new_index_[old] = k;
    gathered_flag_[k] = fixed_flag_[old];
    gathered_position_[k] = fixed_position_[old];
    gathered_cell_[k] = fixed_cell_[old];
    gathered_offsets_[k + 1] = gathered_offsets_[k] + fixed_offsets_[old + 1] - fixed_offsets_[old];
  }
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < n; ++k) {
    const Index old = cell_order_[k];
    FixedPair* out = gathered_pairs_.data() + gathered_offsets_[k];
    for (std::size_t s = fixed_offsets_[old]; s < fixed_offsets_[old + 1]; ++s) {
      *out++ = {new_index_[fixed_pairs_[s].j], fixed_pairs_[s].stencil};
    }
  }
  fixed_flag_.swap(gathered_flag_);
  fixed_position_.swap(gathered_position_);
  fixed_cell_.swap(gathered_cell_);
  fixed_offsets_.swap(gathered_offsets_);
  fixed_pairs_.swap(gathered_pairs_);
}

}  // namespace mps
