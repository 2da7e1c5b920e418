// Direct solve with SuiteSparse CHOLMOD (through Eigen's CholmodSupport): a supernodal or
// simplicial Cholesky factorisation, whichever CHOLMOD picks for the pattern.
#include <Eigen/CholmodSupport>

#include "mps_sim/pressure/pressure_solver.hpp"
#include "mps_sim/pressure/solvers.hpp"

namespace mps {

namespace {
double relative_residual(const SparseMatrixView& A, const ConstVectorView& b,
                         const ConstVectorView& p) {
  const double nb = b.norm();
  return nb > 0.0 ? (b - A * p).norm() / nb : (A * p).norm();
}
}  // namespace

class CholmodSolver : public PressureSolver {
 public:
  std::string name() const override { return "cholmod"; }
  SolveReport solve(const SparseMatrixView& A, const ConstVectorView& b, VectorView p) override {
    SolveReport report;
    if (A.rows() == 0) return report;
    // The pattern changes every step: analyse and factorise each time (CHOLMOD's factor is new
    // storage anyway, so the copy into Eigen's own matrix type costs little beside it).
    llt_.compute(Eigen::SparseMatrix<double>(A));
    if (llt_.info() != Eigen::Success) {
      report.converged = false;
      return report;
    }
    p = llt_.solve(b);
    report.iterations = 1;
    report.residual = relative_residual(A, b, p);
    report.converged = llt_.info() == Eigen::Success;
    return report;
  }

 private:
  Eigen::CholmodDecomposition<Eigen::SparseMatrix<double>, Eigen::Lower> llt_;
};

std::unique_ptr<PressureSolver> make_cholmod_solver() {
  return std::make_unique<CholmodSolver>();
}

}  // namespace mps
