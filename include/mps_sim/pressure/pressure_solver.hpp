#pragma once
// Solvers of the pressure Poisson system behind one small interface, chosen by name in the scene.
#include <Eigen/SparseCore>
#include <memory>
#include <string>

#include "mps_sim/pressure/pressure_settings.hpp"

namespace mps {

// Views, not copies: they bind an Eigen::SparseMatrix / VectorXd and a Map of one (PpeSystem's)
// alike.
using SparseMatrixView = Eigen::Ref<const Eigen::SparseMatrix<double>>;
using ConstVectorView = Eigen::Ref<const Eigen::VectorXd>;
using VectorView = Eigen::Ref<Eigen::VectorXd>;

struct SolveReport {
  int iterations = 0;     // 1 for a direct solve
  double residual = 0.0;  // |b - A p| / |b|
  bool converged = true;
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual std::string name() const = 0;
  // Solves A p = b (A symmetric positive definite, full pattern, column-major). p has b's size;
  // on entry it holds the warm start (iterative solvers use it).
  virtual SolveReport solve(const SparseMatrixView& A, const ConstVectorView& b, VectorView p) = 0;
};

// The solver the settings name (CHOLMOD, or CG with its preconditioner).
std::unique_ptr<PressureSolver> make_pressure_solver(const PressureSettings& settings);

}  // namespace mps
