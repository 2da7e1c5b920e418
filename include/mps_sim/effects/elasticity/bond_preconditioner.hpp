#pragma once
// The preconditioner of the implicit solid (ImplicitSolid): a constant symmetric positive definite
// matrix on the bonded ids,
//
//   H0 = diag(d) + sum_pairs a_p (e_k - e_o)(e_k - e_o)^T,
//
// a diagonal (M / h^2) plus a scalar bond Laplacian, one factor shared by x, y and z. Rows that
// are not free (anchors, particles gone) are identity: not unknowns. CHOLMOD factors it as a
// simplicial LDL^T (cholmod_analyze once, cholmod_factorize whenever the numbers change), so that
// a bond that breaks can leave it by a rank-one downdate (cholmod_updown) instead of a new
// factorisation. Solves go through cholmod_solve2 into dense objects kept between calls: after
// the first, no call allocates.
#include <cholmod.h>

#include <utility>
#include <vector>

#include "mps_sim/core/types.hpp"

namespace mps {

class BondPreconditioner {
 public:
  BondPreconditioner();
  ~BondPreconditioner();
  BondPreconditioner(const BondPreconditioner&) = delete;
  BondPreconditioner& operator=(const BondPreconditioner&) = delete;

  // The pattern: n rows, the free ones, and the pairs (k, o) (each once); a pair couples two free
  // rows, or adds to one free row's diagonal, or (two fixed rows) nothing. Symbolic analysis.
  void analyse(Index n, const std::vector<char>& free, std::vector<std::pair<Index, Index>> pairs);
  // Numeric factorisation with free rows `free` (a subset of the analysed ones), diagonal d (> 0
  // on free rows) and a weight a_p >= 0 per pair (0: the pair is gone). False if CHOLMOD fails.
  bool factorize(const std::vector<char>& free, const std::vector<double>& diagonal,
                 const std::vector<double>& weight);
  // Removes the listed pairs (weights as factorised) from the factor: rank-one downdates.
  bool downdate(const std::vector<int>& pairs);
  // Adds delta[j] (either sign; the result stays positive) to the diagonal of row rows[j]:
  // rank-one updates and downdates.
  bool add_to_diagonal(const std::vector<Index>& rows, const std::vector<double>& delta);
  // x = H0^-1 b on the free rows, 0 on the others.
  void solve(const std::vector<Vec3>& b, std::vector<Vec3>& x);

  bool factorized() const { return factor_ != nullptr && factor_->minor == factor_->n; }
  Index rows() const { return n_; }
  const std::vector<std::pair<Index, Index>>& pairs() const { return pairs_; }

 private:
  cholmod_common common_;
  cholmod_sparse* matrix_ = nullptr;  // lower triangle, the pattern of every pair
  cholmod_factor* factor_ = nullptr;
  cholmod_dense *rhs_ = nullptr, *solution_ = nullptr, *work_y_ = nullptr, *work_e_ = nullptr;
  cholmod_sparse* diagonal_change_ = nullptr;  // C of add_to_diagonal, up to n columns
  Index n_ = 0;
  std::vector<std::pair<Index, Index>> pairs_;
  std::vector<long> pair_entry_;          // where pair p's off-diagonal value is (-1: not stored)
  std::vector<long> diagonal_entry_;      // where row k's diagonal is
  std::vector<char> free_;                // as factorised
  std::vector<double> weight_;            // as factorised (0 once downdated)
  std::vector<int> inverse_permutation_;  // row of id k in the factor
  // One cholmod_updown of the columns (factor row, value), grouped per column.
  bool modify(bool update, const std::vector<std::vector<std::pair<int, double>>>& columns);
};

}  // namespace mps
