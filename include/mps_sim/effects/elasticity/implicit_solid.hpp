#pragma once
// The implicit elastic solid: one backward-Euler step of the elastic solids per fluid step
// (elasticity `integrator: implicit`), in place of the explicit sub-steps.
//
// Method. Backward Euler as a minimisation (the incremental potential; Liu, Bouaziz & Kavan 2017,
// "Quasi-Newton methods for real-time simulation of hyperelastic materials", arXiv 1604.07378;
// Bouaziz et al. 2014, Projective Dynamics): the positions at t + h minimise
//
//   E(x) = |x - x^|^2_M / (2 h^2) + E_elastic(x) + E_damping(x) + E_contact(x; tools at t + h),
//   x^ = x_n + h v_n + h^2 a_ext,   v_{n+1} = (x - x_n) / h,
//
// with E_elastic the elasticity effect's St Venant-Kirchhoff and hourglass energies on the same
// bonds and gradient weights as the explicit sub-steps (Elasticity::energy, whose hourglass and
// damping terms are the exact-gradient forms of the explicit forces), E_damping = (1/2h)
// sum_pairs D_ij |dx_j - dx_i|^2 its bond damping (exactly quadratic, dx = x - x_n), E_contact the
// springs of Eq. 43 (SolidPotential) and a_ext the accelerations of the other effects (gravity).
// The fluid's pressure couples as with the explicit sub-steps: after the pressure step it kicks the
// solid's velocity by h a_p and its position by h^2 a_p (the next step's x_n and v_n carry it); dx
// counts from x_n less that kick, so that the damping does not resist the kick as if it were motion
// (else a static wall would balance h D a_p besides the pressure: 18 times the pressure's force
// on a lining particle at 5 ms, measured on the vessel's coefficients). Anchors are not unknowns:
// they move with their velocity over the step, like walls. Measured on the 2D vessel section:
// taking the pressure instead as a lagged force in x^ (a_ext, no kick) let the jab at 1 m/s blow
// up (the added-mass ratio is about 1.9); the kick keeps it bounded.
//
// Solver. L-BFGS (`history` pairs, warm start from x^) with a backtracking Armijo line search on E,
// preconditioned by the constant matrix H0 = M / h^2 + (kappa + rho nu_d / h) L, L the scalar
// bond Laplacian of the reference configuration and kappa = sqrt(G (lambda + 2G)) between the
// shear and the longitudinal modulus, one factor for x, y and z (BondPreconditioner, CHOLMOD).
// Converged when every solid particle's residual force |dE/dx_i| is below `tolerance` times the
// largest force on one (elastic, at the iterate, or external: the load it balances); a step that
// does not converge within `max_iterations` fails and the stepper rolls it back with half the time
// step. H0 is factorised again (numerically, on the saved analysis) when h leaves [h0 / 1.5, 1.5
// h0] of the factorised h0.
//
// Rupture and cuts. A broken bond leaves E at once (its terms are gone from the energy and its
// gradient). Rupture is checked on the converged positions, the physical state at t + h (an
// iterate of the line search is not one), and the step is solved again from there while bonds
// broke (up to four rounds: the next step checks again). Broken bonds leave H0 by rank-one
// downdates (cholmod_updown), or by a numeric refactorisation when more than
// kDowndatesPerRefactor broke at once.
//
// Limits. Backward Euler damps vibration (the wall's bending mode at a 5 ms step loses about a
// third of its amplitude per period), fine for the squeezed vessel, not for wave propagation.
// Contact sees the tools only at the end of the step (see Contact). The number-density trace
// (Eq. 42 option) has no energy: the implicit integrator refuses it.
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/effects/elasticity/bond_preconditioner.hpp"
#include "mps_sim/effects/pipeline.hpp"
#include "mps_sim/effects/solid_potential.hpp"

namespace mps {

class ImplicitSolid {
 public:
  // How far the last fluid step's pressure kick moved each solid particle (m): the stepper kicks
  // an implicit solid's velocity and position like an explicit one's, and the damping here does
  // not count the kick's displacement as the solid's own motion.
  static constexpr const char* kPressureKick = "solid_pressure_kick";
  // Above this many broken bonds at once, H0 is refactorised instead of downdated.
  static constexpr int kDowndatesPerRefactor = 400;
  // The farthest a particle moves in one iteration, in units of l0.
  static constexpr double kMaxMove = 0.25;

  struct Report {
    int iterations = 0;     // L-BFGS iterations, all rounds
    double residual = 0.0;  // max residual force / the largest force on a particle, at the end
    bool converged = true;
    std::string failure;  // why the step cannot be taken (empty if it can)
  };

  // The integrator of the pipeline's elasticity if its integrator is implicit, else nullptr.
  static std::unique_ptr<ImplicitSolid> create(World& world, const Pipeline& pipeline);
  ImplicitSolid(World& world, Elasticity& elasticity, std::vector<SolidPotential*> potentials,
                std::vector<Effect*> external);

  // Advances the solid particles from t to t + h (positions and velocities); the anchors' and
  // the other walls' motion is left to the caller.
  Report advance(World& world, const NeighborSearch& neighbors, double h);
  // The largest fluid step the potentials allow (contact: the tools' travel).
  TimeStepLimit time_step_limit(const World& world) const;

  // E(x) of the current step at positions x (by bonded id) and its gradient (zero on ids that
  // are not unknowns). Public for tests; valid after advance() set up a step.
  double objective(const World& world, const std::vector<Vec3>& x, std::vector<Vec3>& gradient);
  // The largest residual force of a gradient at the current iterate, over the force scale (the
  // largest elastic or external force on a solid particle).
  double relative_residual(const std::vector<Vec3>& gradient) const;
  const BondPreconditioner& preconditioner() const { return preconditioner_; }
  // H0's diagonal and pair weights for step h, as it should be factorised now.
  void preconditioner_numbers(const World& world, double h, std::vector<double>& diagonal,
                              std::vector<double>& weight) const;

 private:
  // Sets up the step: ids, x_n, v_n, x^, anchors' end positions, the preconditioner.
  std::string begin(World& world, const NeighborSearch& neighbors, double h);
  // L-BFGS from x_ until converged; false if it failed.
  bool minimise(const World& world, Report& report);
  // d = -H g by the two-loop recursion with H0^-1.
  void direction(const std::vector<Vec3>& g, std::vector<Vec3>& d);
  // H0 current for h and the bonds intact now: first analysis, refactorisation or downdates.
  void update_preconditioner(const World& world, double h);
  // The potentials' stiffness (contact) on H0's diagonal, where it changed: rank-one updates.
  void update_potential_stiffness(const World& world);
  void build_preconditioner_pattern();

  Elasticity& elasticity_;
  std::vector<SolidPotential*> potentials_;
  std::vector<Effect*> external_;         // effects acting by add_solid_acceleration (gravity)
  const Elasticity::Settings& settings_;  // the elasticity's (tolerance, max_iterations, history)
  // The residual's force scale: the largest elastic force on a solid particle at the iterate, the
  // largest external one (m a_ext) of the step, or 1e-12 E l0^(d-1) (an unloaded solid at rest).
  double internal_force_ = 0.0, last_internal_force_ = 0.0, load_force_ = 0.0;
  double force_floor_ = 0.0;
  double max_move_ = 0.0;  // m
  double h_ = 0.0;         // the step being solved
  // Per bonded id.
  std::vector<double> mass_;
  std::vector<char> free_;  // unknowns: solid particles still simulated
  std::vector<Vec3> x_start_, damping_start_, x_hat_, x_, g_, d_, trial_x_, trial_g_, velocity_,
      scratch_;
  std::vector<double> id_of_particle_;
  std::vector<Vec3> external_acc_;  // by particle
  // L-BFGS history (a ring of `history` pairs).
  std::vector<std::vector<Vec3>> s_, y_;
  std::vector<double> rho_, alpha_;
  int stored_ = 0, newest_ = -1;
  double energy_ = 0.0;
  // H0.
  BondPreconditioner preconditioner_;
  std::vector<int> pair_bond_;     // the bond (k < o) of each pair
  double factor_h_ = 0.0;          // the h H0 was factorised for (0: not yet)
  std::size_t factor_broken_ = 0;  // broken bonds H0 has accounted for
  std::vector<double> diagonal_, weight_;
  std::vector<double> h0_diagonal_;          // H0's diagonal without the potentials
  std::vector<double> potential_stiffness_;  // the potentials' share of H0's diagonal
  std::vector<double> stiffness_scratch_, changed_stiffness_;
  std::vector<Index> changed_rows_;
};

}  // namespace mps
