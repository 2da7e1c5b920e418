#include "mps_sim/effects/elasticity/bond_preconditioner.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace mps {

BondPreconditioner::BondPreconditioner() {
  cholmod_start(&common_);
  // Simplicial LDL^T: what cholmod_updown modifies in place (a supernodal factor would be
  // converted at the first downdate).
  common_.supernodal = CHOLMOD_SIMPLICIAL;
  common_.final_ll = false;
  // The ordering with the least fill of AMD, METIS and nested dissection (on the vessel's wall,
  // METIS: 1.6M entries in L against AMD's 2.0M). Analysed once.
  common_.nmethods = 3;
}

BondPreconditioner::~BondPreconditioner() {
  cholmod_free_dense(&rhs_, &common_);
  cholmod_free_dense(&solution_, &common_);
  cholmod_free_dense(&work_y_, &common_);
  cholmod_free_dense(&work_e_, &common_);
  cholmod_free_sparse(&diagonal_change_, &common_);
  cholmod_free_factor(&factor_, &common_);
  cholmod_free_sparse(&matrix_, &common_);
  cholmod_finish(&common_);
}

void BondPreconditioner::analyse(Index n, const std::vector<char>& free,
                                 std::vector<std::pair<Index, Index>> pairs) {
  cholmod_free_factor(&factor_, &common_);
  cholmod_free_sparse(&matrix_, &common_);
  n_ = n;
  pairs_ = std::move(pairs);
  // Lower triangle by columns: the diagonal first, then the rows of the pairs below it.
  std::vector<std::vector<std::pair<Index, int>>> below(n);  // (row, pair) per column
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const auto [k, o] = pairs_[p];
    if (!free[k] || !free[o] || k == o) continue;
    below[std::min(k, o)].push_back({std::max(k, o), static_cast<int>(p)});
  }
  std::size_t nnz = static_cast<std::size_t>(n);
  for (auto& column : below) {
    std::sort(column.begin(), column.end());
    nnz += column.size();
  }
  matrix_ = cholmod_allocate_sparse(n, n, nnz, /*sorted=*/1, /*packed=*/1, /*stype=*/-1,
                                    CHOLMOD_REAL, &common_);
  if (matrix_ == nullptr) throw std::runtime_error("CHOLMOD could not allocate the preconditioner");
  auto* col = static_cast<int*>(matrix_->p);
  auto* row = static_cast<int*>(matrix_->i);
  pair_entry_.assign(pairs_.size(), -1);
  diagonal_entry_.assign(n, -1);
  long e = 0;
  for (Index j = 0; j < n; ++j) {
    col[j] = static_cast<int>(e);
    diagonal_entry_[j] = e;
    row[e++] = static_cast<int>(j);
    for (const auto& [i, p] : below[j]) {
      pair_entry_[p] = e;
      row[e++] = static_cast<int>(i);
    }
  }
  col[n] = static_cast<int>(e);
  std::fill_n(static_cast<double*>(matrix_->x), nnz, 0.0);
  factor_ = cholmod_analyze(matrix_, &common_);
  if (factor_ == nullptr) throw std::runtime_error("CHOLMOD could not analyse the preconditioner");
  const auto* perm = static_cast<const int*>(factor_->Perm);
  inverse_permutation_.assign(n, 0);
  for (Index r = 0; r < n; ++r) inverse_permutation_[perm[r]] = static_cast<int>(r);
  // Four columns, the fourth zero: a simplicial solve works on blocks of four right-hand sides and
  // leaves its workspace shaped by the last block, so with three it reallocates it on every call.
  rhs_ = cholmod_zeros(n, 4, CHOLMOD_REAL, &common_);
  cholmod_free_sparse(&diagonal_change_, &common_);
  diagonal_change_ = cholmod_allocate_sparse(n, n, std::max<Index>(n, 1), /*sorted=*/1,
                                             /*packed=*/1, /*stype=*/0, CHOLMOD_REAL, &common_);
  free_.assign(free.begin(), free.end());
  weight_.assign(pairs_.size(), 0.0);
}

bool BondPreconditioner::factorize(const std::vector<char>& free,
                                   const std::vector<double>& diagonal,
                                   const std::vector<double>& weight) {
  auto* value = static_cast<double*>(matrix_->x);
  std::fill_n(value, matrix_->nzmax, 0.0);
  for (Index k = 0; k < n_; ++k) value[diagonal_entry_[k]] = free[k] ? diagonal[k] : 1.0;
  for (std::size_t p = 0; p < pairs_.size(); ++p) {
    const auto [k, o] = pairs_[p];
    const double a = weight[p];
    if (free[k]) value[diagonal_entry_[k]] += a;
    if (free[o]) value[diagonal_entry_[o]] += a;
    if (free[k] && free[o] && pair_entry_[p] >= 0) value[pair_entry_[p]] = -a;
  }
  free_.assign(free.begin(), free.end());
  weight_ = weight;
  return cholmod_factorize(matrix_, factor_, &common_) && factorized();
}

bool BondPreconditioner::downdate(const std::vector<int>& pairs) {
  // C: one column sqrt(a) (e_k - e_o) per pair (the free ends only), in the factor's row order.
  std::vector<std::vector<std::pair<int, double>>> columns;
  for (const int p : pairs) {
    const double a = weight_[p];
    if (!(a > 0.0)) continue;
    weight_[p] = 0.0;
    const auto [k, o] = pairs_[p];
    std::vector<std::pair<int, double>> c;
    if (free_[k]) c.push_back({inverse_permutation_[k], std::sqrt(a)});
    if (free_[o]) c.push_back({inverse_permutation_[o], -std::sqrt(a)});
    if (!c.empty()) columns.push_back(std::move(c));
  }
  return modify(false, columns);
}

bool BondPreconditioner::add_to_diagonal(const std::vector<Index>& rows,
                                         const std::vector<double>& delta) {
  // One column sqrt(|delta|) e_k per row, in the preallocated C (no allocation per step).
  bool ok = true;
  for (const bool update : {true, false}) {
    auto* cp = static_cast<int*>(diagonal_change_->p);
    auto* ci = static_cast<int*>(diagonal_change_->i);
    auto* cx = static_cast<double*>(diagonal_change_->x);
    std::size_t columns = 0;
    for (std::size_t j = 0; j < rows.size(); ++j) {
      if (!free_[rows[j]] || !(update ? delta[j] > 0.0 : delta[j] < 0.0)) continue;
      cp[columns] = static_cast<int>(columns);
      ci[columns] = inverse_permutation_[rows[j]];
      cx[columns++] = std::sqrt(std::abs(delta[j]));
    }
    if (columns == 0) continue;
    cp[columns] = static_cast<int>(columns);
    diagonal_change_->ncol = columns;
    ok = ok && cholmod_updown(update ? 1 : 0, diagonal_change_, factor_, &common_) && factorized();
  }
  return ok;
}

bool BondPreconditioner::modify(bool update,
                                const std::vector<std::vector<std::pair<int, double>>>& columns) {
  if (columns.empty()) return true;
  std::size_t nnz = 0;
  for (const auto& c : columns) nnz += c.size();
  cholmod_sparse* c = cholmod_allocate_sparse(n_, columns.size(), nnz, /*sorted=*/1, /*packed=*/1,
                                              /*stype=*/0, CHOLMOD_REAL, &common_);
  if (c == nullptr) return false;
  auto* cp = static_cast<int*>(c->p);
  auto* ci = static_cast<int*>(c->i);
  auto* cx = static_cast<double*>(c->x);
  std::size_t e = 0;
  for (std::size_t j = 0; j < columns.size(); ++j) {
    cp[j] = static_cast<int>(e);
    std::vector<std::pair<int, double>> sorted = columns[j];
    std::sort(sorted.begin(), sorted.end());
    for (const auto& [r, v] : sorted) {
      ci[e] = r;
      cx[e++] = v;
    }
  }
  cp[columns.size()] = static_cast<int>(e);
  const bool ok = cholmod_updown(update ? 1 : 0, c, factor_, &common_) && factorized();
  cholmod_free_sparse(&c, &common_);
  return ok;
}

void BondPreconditioner::solve(const std::vector<Vec3>& b, std::vector<Vec3>& x) {
  auto* r = static_cast<double*>(rhs_->x);
  for (Index k = 0; k < n_; ++k) {
    for (int a = 0; a < 3; ++a) r[a * n_ + k] = free_[k] ? b[k][a] : 0.0;
  }
  cholmod_solve2(CHOLMOD_A, factor_, rhs_, nullptr, &solution_, nullptr, &work_y_, &work_e_,
                 &common_);
  const auto* s = static_cast<const double*>(solution_->x);
  for (Index k = 0; k < n_; ++k) {
    for (int a = 0; a < 3; ++a) x[k][a] = free_[k] ? s[a * n_ + k] : 0.0;
  }
}

}  // namespace mps
