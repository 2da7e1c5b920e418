#pragma once
// The pressure projection of Fig. 2, after the explicit terms: the temporary number density n*,
// the free surface (n* < beta n0, or the occupancy detector), the pressure Poisson equation
// (Eq. 28) and its solve, the capillary pressure (a surface pressure prescribed by effects,
// extended into the fluid), and the velocity and position correction by the pressure gradient
// (Eq. 27: the minimum-pressure gradient, the smoothed density of fluids of different density,
// or the pairwise form).
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/neighbor_search.hpp"
#include "mps_sim/mps/pair_distances.hpp"
#include "mps_sim/pressure/capillary_pressure.hpp"
#include "mps_sim/pressure/ppe_system.hpp"
#include "mps_sim/pressure/pressure_settings.hpp"
#include "mps_sim/pressure/pressure_solver.hpp"
#include "mps_sim/pressure/surface_detector.hpp"

namespace mps {

// What one solve did (solver iterations add up over the capillary solve).
struct PressureReport {
  int solver_iterations = 0;
  double solver_residual = 0.0;
  bool solver_converged = true;
  double max_density_error = 0.0;  // max |n* - n0| / n0 over interior fluid particles
  double assembly_seconds = 0.0;   // n*, surface, PPE assembly
  double solve_seconds = 0.0;      // the solves
};

class PressureProjection {
 public:
  // The projection of world's particles over the step's neighbour lists (both outlive it).
  // surface_pressure_fields: the scalar fields whose sum free-surface particles are held at
  // (prescribed by effects); none: no capillary pressure. Throws std::invalid_argument for an
  // unknown solver or too many fields.
  PressureProjection(World& world, const NeighborSearch& neighbors, PressureSettings settings,
                     std::vector<std::string> surface_pressure_fields);

  // n*, free surface, Eq. 28 and its solve; particles.pressure holds the result.
  void solve(double dt, PressureReport& report);
  // Eq. 27: u += -dt / rho grad p, x += that times dt.
  void correct(double dt);
  // The last correction's velocity change of every particle (m/s; zero on walls).
  const std::vector<Vec3>& velocity_change() const { return du_; }

  const PressureSettings& settings() const { return settings_; }
  std::string solver_name() const { return solver_->name(); }
  // The largest fluid density (the light phase is every lighter fluid).
  double heaviest_fluid() const { return heaviest_fluid_; }

 private:
  static bool fluid_densities_differ(const World& world);
  static double heaviest_fluid_density(const World& world);
  void smooth_density();
  Vec3 pairwise_pressure_gradient(Index i, const std::vector<double>& pressure,
                                  const std::vector<double>* capillary) const;
  void solve_capillary_pressure(PressureReport& report);
  bool next_to_other_fluid(Index i) const;

  World& world_;
  const NeighborSearch& neighbors_;
  PressureSettings settings_;
  std::vector<std::string> surface_pressure_fields_;
  std::unique_ptr<PressureSolver> solver_;
  std::unique_ptr<SurfaceDetector> surface_;
  PairDistances distances_;  // |r_ij| at x*: the number density's and the PPE's
  PpeSystem ppe_;
  std::vector<double> min_pressure_;
  std::vector<double> density_;           // smoothed density of fluid particles (multiphase scenes)
  std::vector<double> dynamic_pressure_;  // the pressure of Fig. 2 when a capillary one is added
  std::vector<Vec3> du_;                  // the correction's velocity change
  bool multiphase_;        // fluids of different densities (pressure force by pair density)
  double heaviest_fluid_;  // the largest fluid density (multiphase_gradient: pairwise)
};

}  // namespace mps
