#pragma once
// Solvers of the pressure Poisson system behind one small interface, chosen by name in the scene.
#include <Eigen/SparseCore>
#include <memory>
#include <string>

#include "mps_sim/pressure/pressure_settings.hpp"

namespace mps {

struct SolveReport {
  int iterations = 0;     // 1 for a direct solve
  double residual = 0.0;  // |b - A p| / |b|
  bool converged = true;
};

class PressureSolver {
 public:
  virtual ~PressureSolver() = default;
  virtual std::string name() const = 0;
  // Solves A p = b. On entry p holds the warm start (iterative solvers use it).
  virtual SolveReport solve(const Eigen::SparseMatrix<double>& A, const Eigen::VectorXd& b,
                            Eigen::VectorXd& p) = 0;
};

// "cholmod" or "cg"; throws std::invalid_argument naming the unknown solver.
std::unique_ptr<PressureSolver> make_pressure_solver(const PressureSettings& settings);

}  // namespace mps
