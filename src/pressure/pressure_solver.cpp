#include "mps_sim/pressure/pressure_solver.hpp"

#include "mps_sim/pressure/solvers.hpp"

namespace mps {

std::unique_ptr<PressureSolver> make_pressure_solver(const PressureSettings& s) {
  if (s.solver == PressureSettings::Solver::Cholmod) return make_cholmod_solver();
  return make_cg_solver(s);
}

}  // namespace mps
