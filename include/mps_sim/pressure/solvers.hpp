#pragma once
// Constructors of the concrete pressure solvers (used by make_pressure_solver).
#include <memory>

#include "mps_sim/pressure/pressure_solver.hpp"

namespace mps {

std::unique_ptr<PressureSolver> make_cholmod_solver();
std::unique_ptr<PressureSolver> make_cg_solver(const PressureSettings& settings);
// CG preconditioned by algebraic multigrid (hypre BoomerAMG); make_cg_solver's "amg".
std::unique_ptr<PressureSolver> make_amg_cg_solver(const PressureSettings& settings);

}  // namespace mps
