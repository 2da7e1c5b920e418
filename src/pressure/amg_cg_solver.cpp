// Conjugate gradient preconditioned by algebraic multigrid: hypre's PCG with one BoomerAMG
// V-cycle per iteration. Jacobi-preconditioned CG needs iterations that grow like N^(1/3) on
// the 3D PPE (37 at 14k particles, 199 at 730k); a multigrid cycle removes the smooth error on
// every scale at once, so the iteration count stays nearly flat with the particle count.
//
// hypre is built on MPI (Debian's libhypre); the engine runs it on MPI_COMM_SELF, one process,
// and initialises MPI itself when the program has not (see HypreRuntime).
#include <HYPRE.h>
#include <HYPRE_parcsr_ls.h>
#include <mpi.h>

#include <numeric>
#include <stdexcept>
#include <vector>

#include "mps_sim/pressure/pressure_solver.hpp"
#include "mps_sim/pressure/solvers.hpp"

namespace mps {

namespace {

// MPI and hypre are process-wide libraries: they are initialised once, at the first AMG solve,
// and finalised at exit. A program that runs MPI itself keeps ownership of it.
class HypreRuntime {
 public:
  static void ensure() { static const HypreRuntime runtime; }
  HypreRuntime(const HypreRuntime&) = delete;
  HypreRuntime& operator=(const HypreRuntime&) = delete;

 private:
  HypreRuntime() {
    int initialised = 0;
    MPI_Initialized(&initialised);
    if (initialised == 0) {
      if (MPI_Init(nullptr, nullptr) != MPI_SUCCESS) {
        throw std::runtime_error("pressure solver cg/amg: MPI_Init failed (hypre needs MPI)");
      }
      owns_mpi_ = true;
    }
    HYPRE_Init();
  }
  ~HypreRuntime() {
    HYPRE_Finalize();
    int finalised = 0;
    MPI_Finalized(&finalised);
    if (owns_mpi_ && finalised == 0) MPI_Finalize();
  }
  bool owns_mpi_ = false;
};

// A hypre IJ matrix (CSR on one process) holding a copy of an Eigen matrix.
class HypreMatrix {
 public:
  HypreMatrix() = default;
  HypreMatrix(const HypreMatrix&) = delete;
  HypreMatrix& operator=(const HypreMatrix&) = delete;
  ~HypreMatrix() { reset(); }

  // A is symmetric: its compressed columns are its rows.
  void assign(const SparseMatrixView& A, const std::vector<HYPRE_Int>& rows) {
    reset();
    const auto n = static_cast<HYPRE_Int>(A.rows());
    HYPRE_IJMatrixCreate(MPI_COMM_SELF, 0, n - 1, 0, n - 1, &ij_);
    HYPRE_IJMatrixSetObjectType(ij_, HYPRE_PARCSR);
    row_sizes_.resize(static_cast<std::size_t>(n));
    for (HYPRE_Int i = 0; i < n; ++i) {
      row_sizes_[static_cast<std::size_t>(i)] = A.outerIndexPtr()[i + 1] - A.outerIndexPtr()[i];
    }
    HYPRE_IJMatrixSetRowSizes(ij_, row_sizes_.data());
    HYPRE_IJMatrixInitialize(ij_);
    HYPRE_IJMatrixSetValues(ij_, n, row_sizes_.data(), rows.data(), A.innerIndexPtr(),
                            A.valuePtr());
    HYPRE_IJMatrixAssemble(ij_);
    HYPRE_IJMatrixGetObject(ij_, reinterpret_cast<void**>(&parcsr_));
  }
  HYPRE_ParCSRMatrix parcsr() const { return parcsr_; }

 private:
  void reset() {
    if (ij_ != nullptr) HYPRE_IJMatrixDestroy(ij_);
    ij_ = nullptr;
    parcsr_ = nullptr;
  }
  HYPRE_IJMatrix ij_ = nullptr;
  HYPRE_ParCSRMatrix parcsr_ = nullptr;
  std::vector<HYPRE_Int> row_sizes_;
};

// A hypre IJ vector on one process.
class HypreVector {
 public:
  HypreVector() = default;
  HypreVector(const HypreVector&) = delete;
  HypreVector& operator=(const HypreVector&) = delete;
  ~HypreVector() { reset(); }

  void assign(const ConstVectorView& v, const std::vector<HYPRE_Int>& rows) {
    reset();
    const auto n = static_cast<HYPRE_Int>(v.size());
    HYPRE_IJVectorCreate(MPI_COMM_SELF, 0, n - 1, &ij_);
    HYPRE_IJVectorSetObjectType(ij_, HYPRE_PARCSR);
    HYPRE_IJVectorInitialize(ij_);
    HYPRE_IJVectorSetValues(ij_, n, rows.data(), v.data());
    HYPRE_IJVectorAssemble(ij_);
    HYPRE_IJVectorGetObject(ij_, reinterpret_cast<void**>(&par_));
  }
  void copy_to(VectorView v, const std::vector<HYPRE_Int>& rows) const {
    HYPRE_IJVectorGetValues(ij_, static_cast<HYPRE_Int>(v.size()), rows.data(), v.data());
  }
  HYPRE_ParVector par() const { return par_; }

 private:
  void reset() {
    if (ij_ != nullptr) HYPRE_IJVectorDestroy(ij_);
    ij_ = nullptr;
    par_ = nullptr;
  }
  HYPRE_IJVector ij_ = nullptr;
  HYPRE_ParVector par_ = nullptr;
};

// The hierarchy is built by build_hierarchy() before PCG runs; PCG's own setup call does nothing.
HYPRE_Int keep_hierarchy(HYPRE_Solver, HYPRE_ParCSRMatrix, HYPRE_ParVector, HYPRE_ParVector) {
  return 0;
}

class AmgCgSolver : public PressureSolver {
 public:
  AmgCgSolver(double tolerance, int max_iterations)
      : tolerance_(tolerance), max_iterations_(max_iterations) {}
  AmgCgSolver(const AmgCgSolver&) = delete;
  AmgCgSolver& operator=(const AmgCgSolver&) = delete;
  ~AmgCgSolver() override { destroy_hierarchy(); }

  std::string name() const override { return "cg/amg"; }

  SolveReport solve(const SparseMatrixView& A, const ConstVectorView& b, VectorView p) override {
    SolveReport report;
    if (A.rows() == 0) return report;
    if (!A.isCompressed()) throw std::logic_error("cg/amg: the PPE matrix must be compressed");
    HypreRuntime::ensure();  // at the first solve: loading a scene never starts MPI
    const double b_norm = b.norm();
    if (b_norm == 0.0) {
      p.setZero();
      return report;
    }
    set_rows(A.rows());
    matrix_.assign(A, rows_);
    rhs_.assign(b, rows_);
    solution_.assign(p, rows_);
    build_hierarchy();  // every step: the PPE's rows (non-surface particles) change between steps
    run_pcg(report);
    solution_.copy_to(p, rows_);
    return report;
  }

 private:
  void set_rows(Eigen::Index n) {
    if (static_cast<Eigen::Index>(rows_.size()) == n) return;
    rows_.resize(static_cast<std::size_t>(n));
    std::iota(rows_.begin(), rows_.end(), 0);
  }

  // BoomerAMG as a preconditioner: one V-cycle per CG iteration. HMIS coarsening with one level
  // of aggressive coarsening and extended+i interpolation truncated to 4 entries per row (hypre's
  // advice for 3D operators with wide stencils: the MPS Laplacian has about 90 entries per row),
  // a strength threshold of 0.5 (3D), Gauss-Seidel forward on the way down and backward on the
  // way up, so that the cycle is symmetric as CG needs, and a direct solve on the coarsest level.
  // Measured on the 3D dam break, one thread, us per particle-step of the solve (iterations):
  // at 270k particles this smoother 7.0 (10), hypre's symmetric Gauss-Seidel 10.4 (9), l1-Jacobi
  // 6.7 (14); at 732k this smoother 6.7 (10), l1-Jacobi 10.4 (14).
  void build_hierarchy() {
    destroy_hierarchy();
    HYPRE_BoomerAMGCreate(&amg_);
    HYPRE_BoomerAMGSetPrintLevel(amg_, 0);
    HYPRE_BoomerAMGSetMaxIter(amg_, 1);
    HYPRE_BoomerAMGSetTol(amg_, 0.0);
    HYPRE_BoomerAMGSetCoarsenType(amg_, 10);  // HMIS
    HYPRE_BoomerAMGSetAggNumLevels(amg_, 1);
    HYPRE_BoomerAMGSetInterpType(amg_, 6);  // extended+i
    HYPRE_BoomerAMGSetPMaxElmts(amg_, 4);
    HYPRE_BoomerAMGSetStrongThreshold(amg_, 0.5);
    HYPRE_BoomerAMGSetNumSweeps(amg_, 1);
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 3, 1);  // down: Gauss-Seidel forward
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 4, 2);  // up: Gauss-Seidel backward
    HYPRE_BoomerAMGSetCycleRelaxType(amg_, 9, 3);  // coarsest level: Gaussian elimination
    HYPRE_BoomerAMGSetup(amg_, matrix_.parcsr(), rhs_.par(), solution_.par());
  }

  void run_pcg(SolveReport& report) {
    HYPRE_Solver pcg = nullptr;
    HYPRE_ParCSRPCGCreate(MPI_COMM_SELF, &pcg);
    HYPRE_ParCSRPCGSetTol(pcg, tolerance_);
    HYPRE_ParCSRPCGSetMaxIter(pcg, max_iterations_);
    HYPRE_ParCSRPCGSetTwoNorm(pcg, 1);  // |b - A p| / |b|, as the Eigen solvers report
    HYPRE_ParCSRPCGSetPrecond(pcg, HYPRE_BoomerAMGSolve, keep_hierarchy, amg_);
    HYPRE_ParCSRPCGSetup(pcg, matrix_.parcsr(), rhs_.par(), solution_.par());
    const HYPRE_Int status =
        HYPRE_ParCSRPCGSolve(pcg, matrix_.parcsr(), rhs_.par(), solution_.par());
    HYPRE_Int iterations = 0;
    HYPRE_ParCSRPCGGetNumIterations(pcg, &iterations);
    HYPRE_ParCSRPCGGetFinalRelativeResidualNorm(pcg, &report.residual);
    HYPRE_ParCSRPCGDestroy(pcg);
    HYPRE_ClearAllErrors();
    report.iterations = iterations;
    report.converged = status == 0 && report.residual <= tolerance_;
  }

  void destroy_hierarchy() {
    if (amg_ != nullptr) HYPRE_BoomerAMGDestroy(amg_);
    amg_ = nullptr;
  }

  double tolerance_;
  int max_iterations_;
  std::vector<HYPRE_Int> rows_;
  HypreMatrix matrix_;
  HypreVector rhs_;
  HypreVector solution_;
  HYPRE_Solver amg_ = nullptr;
};

}  // namespace

std::unique_ptr<PressureSolver> make_amg_cg_solver(const PressureSettings& s) {
  return std::make_unique<AmgCgSolver>(s.tolerance, s.max_iterations);
}

}  // namespace mps
