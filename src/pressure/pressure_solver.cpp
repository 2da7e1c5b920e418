#include "mps_sim/pressure/pressure_solver.hpp"

#include <stdexcept>

#include "mps_sim/pressure/solvers.hpp"

namespace mps {

std::unique_ptr<PressureSolver> make_pressure_solver(const PressureSettings& s) {
  if (s.solver == "cholmod") return make_cholmod_solver();
  if (s.solver == "cg") return make_cg_solver(s);
  throw std::invalid_argument("unknown pressure solver '" + s.solver +
                              "' (expected cholmod or cg)");
}

}  // namespace mps
