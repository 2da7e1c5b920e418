// Preconditioned conjugate gradient, warm-started from the last step's pressure.
//
// The iteration is Eigen's internal::conjugate_gradient, line for line (the same stopping test
// |b - A p| < tol |b| and the same sparse product, which Eigen runs on every OpenMP thread), with
// its work vectors kept here between solves: Eigen's ConjugateGradient allocates its four work
// vectors, and DiagonalPreconditioner its inverse diagonal, at every solve whose size differs from
// the last, i.e. at every step, since the free surface changes the number of rows. These keep the
// largest size seen, so that the step loop allocates nothing.
#include <Eigen/IterativeLinearSolvers>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "mps_sim/pressure/pressure_solver.hpp"
#include "mps_sim/pressure/solvers.hpp"

namespace mps {

namespace {

// A vector that keeps its largest size; head(m) is the part in use (its values are not kept when
// it grows). It grows by half again, as std::vector does, so a system that grows by a few rows at
// each step does not reallocate at each step.
class WorkVector {
 public:
  Eigen::VectorBlock<Eigen::VectorXd> head(Eigen::Index m) {
    if (storage_.size() < m) storage_.resize(m + m / 2);
    return storage_.head(m);
  }

 private:
  Eigen::VectorXd storage_;
};

// Jacobi: z = r / diag(A) (1 where the diagonal is zero, as Eigen's DiagonalPreconditioner).
class JacobiPreconditioner {
 public:
  bool compute(const SparseMatrixView& A) {
    auto inverse = inverse_diagonal_.head(A.cols());
#pragma omp parallel for schedule(static)
    for (Eigen::Index j = 0; j < A.outerSize(); ++j) {
      inverse[j] = 1.0;
      for (SparseMatrixView::InnerIterator it(A, j); it; ++it) {
        if (it.row() == j && it.value() != 0.0) inverse[j] = 1.0 / it.value();
      }
    }
    return true;
  }
  template <typename In, typename Out>
  void apply(const In& r, Out&& z) {
    z = inverse_diagonal_.head(r.size()).cwiseProduct(r);
  }

 private:
  WorkVector inverse_diagonal_;
};

// Eigen's incomplete Cholesky (with its own storage: it allocates at every factorisation).
class IncompleteCholeskyPreconditioner {
 public:
  bool compute(const SparseMatrixView& A) {
    ic_.compute(A);
    return ic_.info() == Eigen::Success;
  }
  template <typename In, typename Out>
  void apply(const In& r, Out&& z) {
    z = ic_.solve(r);
  }

 private:
  Eigen::IncompleteCholesky<double> ic_;
};

template <typename Preconditioner>
class CgSolver : public PressureSolver {
 public:
  CgSolver(std::string name, double tolerance, int max_iterations)
      : name_(std::move(name)), tolerance_(tolerance), max_iterations_(max_iterations) {}
  std::string name() const override { return name_; }

  SolveReport solve(const SparseMatrixView& A, const ConstVectorView& b, VectorView x) override {
    SolveReport report;
    const Eigen::Index m = A.rows();
    if (m == 0) return report;
    const double b_norm2 = b.squaredNorm();
    if (b_norm2 == 0.0) {
      x.setZero();
      return report;
    }
    if (!preconditioner_.compute(A)) {
      report.converged = false;
      return report;
    }
    // A is symmetric with its full pattern: A^T x is A x, and Eigen parallelises the product
    // of a row-major (transposed column-major) sparse matrix over OpenMP threads.
    const auto At = A.transpose();
    auto r = residual_.head(m);
    auto d = direction_.head(m);
    auto z = preconditioned_.head(m);
    auto Ad = product_.head(m);

    r.noalias() = b - At * x;
    const double threshold =
        std::max(tolerance_ * tolerance_ * b_norm2, std::numeric_limits<double>::min());
    double r_norm2 = r.squaredNorm();
    int k = 0;
    if (r_norm2 >= threshold) {
      preconditioner_.apply(r, d);
      double rz = r.dot(d);
      while (k < max_iterations_) {
        Ad.noalias() = At * d;
        const double alpha = rz / d.dot(Ad);
        x += alpha * d;
        r -= alpha * Ad;
        r_norm2 = r.squaredNorm();
        if (r_norm2 < threshold) break;
        preconditioner_.apply(r, z);
        const double rz_old = rz;
        rz = r.dot(z);
        d = z + (rz / rz_old) * d;
        ++k;
      }
    }
    report.iterations = k;
    report.residual = std::sqrt(r_norm2 / b_norm2);
    report.converged = report.residual <= tolerance_;
    return report;
  }

 private:
  std::string name_;
  double tolerance_;
  int max_iterations_;
  Preconditioner preconditioner_;
  WorkVector residual_, direction_, preconditioned_, product_;
};

}  // namespace

std::unique_ptr<PressureSolver> make_cg_solver(const PressureSettings& s) {
  switch (s.preconditioner) {
    case PressureSettings::Preconditioner::IncompleteCholesky:
      return std::make_unique<CgSolver<IncompleteCholeskyPreconditioner>>(
          "cg/incomplete_cholesky", s.tolerance, s.max_iterations);
    case PressureSettings::Preconditioner::Amg:
      return make_amg_cg_solver(s);
    case PressureSettings::Preconditioner::Jacobi:
      break;
  }
  return std::make_unique<CgSolver<JacobiPreconditioner>>("cg/jacobi", s.tolerance,
                                                          s.max_iterations);
}

}  // namespace mps
