// Preconditioned conjugate gradient (Eigen), warm-started from the last step's pressure.
#include <Eigen/IterativeLinearSolvers>
#include <stdexcept>

#include "mps_sim/pressure/pressure_solver.hpp"
#include "mps_sim/pressure/solvers.hpp"

namespace mps {

namespace {

template <typename Preconditioner>
class CgSolver : public PressureSolver {
 public:
  CgSolver(std::string name, double tolerance, int max_iterations) : name_(std::move(name)) {
    cg_.setTolerance(tolerance);
    cg_.setMaxIterations(max_iterations);
  }
  std::string name() const override { return name_; }
  SolveReport solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                    Eigen::VectorXd& p) override {
    SolveReport report;
    if (A.rows() == 0) return report;
    cg_.compute(A);
    if (p.size() != b.size()) p.setZero(b.size());
    p = cg_.solveWithGuess(b, p);
    report.iterations = static_cast<int>(cg_.iterations());
    report.residual = cg_.error();
    report.converged = cg_.info() == Eigen::Success;
    return report;
  }

 private:
  std::string name_;
  Eigen::ConjugateGradient<Eigen::SparseMatrix<double>, Eigen::Lower | Eigen::Upper, Preconditioner>
      cg_;
};

}  // namespace

std::unique_ptr<PressureSolver> make_cg_solver(const PressureSettings& s) {
  if (s.preconditioner == "jacobi") {
    return std::make_unique<CgSolver<Eigen::DiagonalPreconditioner<double>>>(
        "cg/jacobi", s.tolerance, s.max_iterations);
  }
  if (s.preconditioner == "incomplete_cholesky") {
    return std::make_unique<CgSolver<Eigen::IncompleteCholesky<double>>>(
        "cg/incomplete_cholesky", s.tolerance, s.max_iterations);
  }
  if (s.preconditioner == "amg") return make_amg_cg_solver(s);
  throw std::invalid_argument("unknown preconditioner '" + s.preconditioner +
                              "' (expected jacobi, incomplete_cholesky or amg)");
}

}  // namespace mps
