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

template <typename Visit>
void NeighborSearch::for_each_candidate(Index i, const Vec3& x, Visit&& visit) const {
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
        for (Index s = cell_start_[cell]; s < cell_start_[cell + 1]; ++s) visit(cell_order_[s]);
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

void NeighborSearch::build(const std::vector<Vec3>& position, const Domain& domain, double radius) {
  bin(position, domain, radius);
  const auto n = static_cast<Index>(position.size());

  // One pass: each thread searches a contiguous range of particles into its own buffer, then the
  // buffers are concatenated in particle order (no second search for counting).
  assign_growing(counts_, static_cast<std::size_t>(n), Index{0});
  offsets_.resize(n + 1);
  const double r2 = radius * radius;
#pragma omp parallel
  {
    const int nt = omp_get_num_threads();
    const int tid = omp_get_thread_num();
#pragma omp single
    thread_buffers_.resize(nt);
    auto& local = thread_buffers_[tid];
    local.clear();
    const Index i0 = static_cast<Index>(std::int64_t(n) * tid / nt);
    const Index i1 = static_cast<Index>(std::int64_t(n) * (tid + 1) / nt);
    for (Index i = i0; i < i1; ++i) {
      const std::size_t before = local.size();
      for_each_candidate(i, position[i], [&](Index j) {
        if (j != i && domain.displacement(position[i], position[j]).squaredNorm() < r2) {
          local.push_back(j);
        }
      });
      counts_[i] = static_cast<Index>(local.size() - before);
    }
#pragma omp barrier
#pragma omp single
    {
      offsets_[0] = 0;
      for (Index i = 0; i < n; ++i) offsets_[i + 1] = offsets_[i] + counts_[i];
      indices_.resize(offsets_[n]);
    }
    std::copy(local.begin(), local.end(), indices_.begin() + offsets_[i0]);
  }
}

}  // namespace mps
