#pragma once
// Elastic solids (section 6 of the chapter, Eq. 40-42): the vessel wall, and the elastic filling
// of the first vessel variant.
//
// Stress. Eq. 40 in its standard sign, sigma = lambda tr(eps) I + 2 G eps (the chapter prints
// -lambda tr(eps), which with its Eq. 42 sign would make compression tensile), with the Lame
// parameters of Eq. 41. For large deformation and rotation the strain is the Green-Lagrange
// strain E = (F^T F - I) / 2 of the deformation gradient F measured on the reference neighbour
// configuration (total Lagrangian particle form, e.g. Ganzenmueller 2015), and the stress is the
// St Venant-Kirchhoff law S = lambda tr(E) I + 2 G E: Eq. 40 for small strain, frame-invariant
// for large rotation.
//
//   F_i = sum_j x_ij c_ij^T           (x_ij = x_j - x_i now, c_ij: gradient weights of the
//                                      reference bonds X_ij, see gradient_weights)
//   f_i = V sum_j (P_i c_ij - P_j c_ji),  P = F S  (first Piola-Kirchhoff)
//
// f_i is minus the gradient of the stored energy sum_i V Psi(F_i), so pair forces are equal and
// opposite: linear and angular momentum are conserved. A hourglass term (Ganzenmueller 2015,
// coefficient `hourglass`) stiffens the zero-energy modes the averaged F cannot see.
//
// Trace of strain (scene key `volumetric_strain`):
//  - "deformation_gradient" (default): tr(E) from F, as above;
//  - "number_density": Eq. 42 as the chapter does, tr(eps) = -c_i (n_i - n0_i) / n_i, from the
//    number density of i's bonded neighbours. Two changes make it usable: n0_i is i's own initial
//    number density (a thin wall's surface particles have far fewer neighbours than the bulk
//    n0, and Eq. 42 with the bulk n0 would read that as a huge dilatation), and
//    c_i = d n0_i / sum_j (re / |X_ij|) calibrates it so that a uniform stretch gives the exact
//    trace (Eq. 42 as printed is off by that factor, about 1.6 in 3D).
//
// Clamps: particles of the `anchors` materials (fixed walls) are bonded to the solid like its own
// particles but never move, which clamps the solid where they touch.
//
// Damping (`damping`, m^2/s): a Kelvin-Voigt-like viscosity on the bonds, nu_d lap(u) with the
// MPS Laplacian over bonded neighbours; it damps relative motion only.
//
// Integrator (`integrator`):
//  - explicit (default): symplectic-Euler sub-steps inside each fluid step
//    (Stepper::advance_solids) with the forces above (add_solid_acceleration); this effect bounds
//    the sub-step by the longitudinal wave speed, dt_s = courant l0 / sqrt((lambda + 2G) / rho);
//  - implicit: one backward-Euler step per fluid step (ImplicitSolid,
//    elasticity/implicit_solid.hpp) to the relative force residual `tolerance` in at most
//    `max_iterations` L-BFGS iterations with `history` pairs; it minimises energy() below, so it
//    needs the deformation-gradient trace.
//
// The energy of the implicit step (energy(), elasticity/elastic_energy.cpp) is the stored energy
// of the same stress on the same bonds, written so that its gradient is exact (a line search needs
// the force to be minus the derivative of the energy it measures):
//  - F_i = I + sum_j (x_ij - X_ij) c_ij^T with X_ij from double-precision reference positions
//    (exactly I at rest; the single-precision c_ij alone leave a self-stress of ~1e-7 E);
//  - hourglass: each bond's error u_ij = (F_i + F_j - 2 I) X_ij - 2 (x_ij - X_ij) read along the
//    bond, g_ij = u_ij . x_ij / |x_ij|, stores phi_ij = C_ij w_ij g_ij^2 / (4 |X_ij|^2),
//    C = hourglass E V / (2 n0) (pair mean), differentiated through F_i, F_j and the bond's
//    direction as well (the explicit force above is Ganzenmueller's, with F held fixed);
//  - damping: the Rayleigh dissipation (h/2) sum_pairs D_ij |v_j - v_i|^2 with the pair-symmetric
//    D_ij = nu_d V w_ij (rho_i a_i + rho_j a_j) / 2 (a_i: i's Laplacian coefficient), where the
//    explicit force uses i's own a_i (the same inside a uniform solid, not at its surface).
//
// Rupture (section 6, "rupture and bleeding"; off unless a key below is set). The reference bonds
// are the links that carry stress, so rupture lives here: a broken bond is removed from the sums
// above (F_i, f_i, the hourglass and damping terms), for good -- it never heals, so a breach stays
// open. The gradient weights c of each particle that lost a bond are refitted on its remaining
// bonds (like a surface particle's one-sided fit), so its F stays exact for uniform deformation.
// A bond breaks
//  - by strain (`rupture_strain`, > 0): when its stretch |x_ij| / |X_ij| - 1 exceeds the threshold
//    (the critical-stretch criterion of bond-based peridynamics), checked at every sub-step (and
//    after each implicit solve, see ImplicitSolid);
//  - by a cut: `cuts: [{t, point, radius}]` in the scene (applied at the first sub-step at or after
//    t), or cut() from outside (the ROS node's ~cut service). A cut breaks exactly the bonds that
//    pass within `radius` of `point` (the segment x_i-x_j, current positions, comes that close):
//    a ball swept through the wall, so a radius above half the wall's thickness severs it
//    cleanly, and the particles inside the ball come loose.
// Each step that broke bonds emits `wall_ruptured` (centroid of the broken bonds' midpoints, value:
// bonds broken) and each scene cut `wall_cut` (the cut point, value: bonds broken); a bond counts
// once (i-j and j-i are one bond). The field `damage` is the share of a particle's reference bonds
// that are broken (0 intact .. 1 detached). Breaking is irreversible: a step that is rolled back
// keeps the bonds it broke.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/effects/effect.hpp"

namespace mps {

class Elasticity : public Effect {
 public:
  using Mat3 = Eigen::Matrix3d;

  struct Settings {
    bool strain_from_number_density = false;  // volumetric_strain: number_density (Eq. 42)
    bool quadratic_gradient = true;           // gradient: quadratic (default) or linear
    double hourglass = 0.1;                   // hourglass-control coefficient (dimensionless)
    double damping = 0.0;                     // bond viscosity, m^2/s
    double courant = 0.5;                     // sub-step in units of l0 / c_p
    std::vector<std::string> anchors;         // fixed_wall materials the solids are clamped to
    double rupture_strain = 0.0;              // bond stretch at which a bond breaks (0: never)
    struct Cut {
      double time;    // s
      Vec3 point;     // m
      double radius;  // m
    };
    std::vector<Cut> cuts;  // timed cuts, in time order
    enum class Integrator { Explicit, Implicit };
    Integrator integrator = Integrator::Explicit;
    // integrator: implicit (ImplicitSolid)
    double tolerance = 1e-2;   // max residual force / the largest force on a particle
    int max_iterations = 200;  // L-BFGS iterations per solve before the step fails
    int history = 6;           // L-BFGS pairs kept
  };

  // Particle fields: the bonded id (-1: not bonded), and two output fields for ParaView/RViz.
  static constexpr const char* kBondId = "elastic_id";
  static constexpr const char* kVonMises = "von_mises_stress";  // Pa (Cauchy stress)
  static constexpr const char* kStrain = "equivalent_strain";   // von Mises equivalent strain
  static constexpr const char* kDamage = "damage";  // share of the reference bonds broken, 0..1

  Elasticity(World& world, Settings settings);

  std::string name() const override { return "elasticity"; }
  void add_solid_acceleration(const SolidContext& ctx, std::vector<Vec3>& acc) override;
  TimeStepLimit solid_time_step_limit(const World& world) const override;
  void end_step(const EffectContext& ctx, EventLog& events) override;

  // Breaks every intact bond that passes within radius of point now and returns how many
  // broke (the bonds are built first if no step has been taken). Their force is gone from the
  // next sub-step on. point must be finite and radius > 0 (std::invalid_argument otherwise).
  int cut(World& world, const Vec3& point, double radius);
  std::size_t bonds() const { return bond_other_.size() / 2; }  // reference bonds (pairs)
  std::size_t broken_bonds() const { return broken_total_; }
  const Settings& settings() const { return settings_; }

  // ---- What the implicit integrator (ImplicitSolid) needs ----
  // Bonded ids: every solid particle, then the anchor particles bonded to one. Valid once the
  // bonds are built (begin_step).
  Index ids() const { return static_cast<Index>(index_of_id_.size()); }
  Index particle_of_id(Index k) const { return index_of_id_[k]; }  // -1: left the domain
  bool moves(Index k) const { return moves_[k] != 0; }  // a solid particle still simulated
  Index material_of_id(Index k) const { return stress_material_[k]; }  // an anchor: its solid's
  double mass_of_id(const World& world, Index k) const;
  // The reference bonds from the positions now, unless built already (the implicit stepper builds
  // them before its first step, so that rolling that step back keeps them).
  void build_reference(World& world);
  // The start of a step: the bonds are built on the first call, each id is located (particles
  // are reordered between steps) and the timed cuts due by now are applied.
  void begin_step(World& world, const NeighborSearch& neighbors);
  // The stored energy at positions x (by id): St Venant-Kirchhoff and hourglass, plus the damping
  // term (h/2) sum_pairs D_ij |v_j - v_i|^2 if velocities v (by id) are given (see the header);
  // writes its gradient (N, by id; moving ids only) to gradient. Keeps F and P for
  // write_output_fields. Deformation-gradient trace only.
  double energy(const World& world, const std::vector<Vec3>& x, const std::vector<Vec3>* v,
                double h, std::vector<Vec3>& gradient);
  // The von Mises stress, strain and damage fields from the last energy() call.
  void write_output_fields(World& world) const;
  // Breaks the bonds stretched beyond rupture_strain at the particles' positions now (counted in
  // the step's wall_ruptured event); returns how many broke.
  int break_overstretched_bonds(World& world);
  // The bond graph (CSR by id, one direction per entry), and bond b's (of id k) scalar Laplacian
  // weight V w (a_k + a_j) / 2 (m) with the Laplacian coefficients a of the reference
  // configuration (before any refit): D_kj / (nu_d rho) for one material.
  const std::vector<int>& bond_start() const { return bond_start_; }
  const std::vector<Index>& bond_other() const { return bond_other_; }
  const std::vector<char>& bond_intact() const { return bond_intact_; }
  double reference_bond_laplacian(Index k, int b) const {
    return 0.5 * volume_ * bond_w_[b] *
           (reference_laplacian_coefficient_[k] + reference_laplacian_coefficient_[bond_other_[b]]);
  }

 private:
  struct Bond {
    Index other;  // bonded id of the neighbour
    Vec3 X;       // reference X_j - X_i
    double w;     // reference weight w(|X|)
    Vec3 c;       // gradient weight c_ij
    int reverse;  // index of the bond j -> i
  };
  void build_bonds(World& world, const NeighborSearch& neighbors);
  // The explicit sub-step's F_i and P_i for every bonded id; the output fields too if outputs is
  // set.
  void update_deformation(World& world, bool outputs);
  // Id k's output fields (particle i) from F_k and P_k.
  void write_output_fields_of(Index k, Index i, std::vector<double>& von_mises,
                              std::vector<double>& strain, std::vector<double>& damage) const;
  // The three passes of energy(): F and P (returns the strain energy); the hourglass and damping
  // terms (returns their energy, writes their direct gradient, adds the hourglass's dE/dF); the
  // gradient through F.
  double deformation_and_stress(const World& world, const std::vector<Vec3>& x);
  double hourglass_and_damping(const World& world, const std::vector<Vec3>& x,
                               const std::vector<Vec3>* v, double h, std::vector<Vec3>& gradient);
  void add_stress_gradient(std::vector<Vec3>& gradient) const;
  // Id k's damping and hourglass coefficients of energy() (from its material and Laplacian
  // coefficient).
  void update_pair_coefficients(const World& world, Index k);
  // Where each id is now (particles are reordered between steps); an id whose particle left the
  // domain (removed by the stepper) loses its bonds and stops moving.
  void locate_ids(World& world);
  // Bonds (one direction each) stretched beyond rupture_strain now.
  std::vector<int> overstretched_bonds(const World& world) const;
  // Breaks the listed bonds and their reverses (intact ones only), refits the gradient weights
  // of every id that lost a bond; returns the bonds broken and adds their midpoints to *sum.
  int break_bonds(World& world, const std::vector<int>& list, Vec3* sum);
  // c_ij of id k from its intact bonds (and the per-id coefficients that depend on them).
  void refit(Index k, int d, double re);
  // sum_j c_ij of id k (its own stress's share of f_i).
  void sum_gradient_weights(Index k);
  struct PendingEvent {
    double time;
    std::string type, message;
    Vec3 position;
    double count;
  };

  Settings settings_;
  // Per bonded id (CSR bonds): the reference configuration, fixed at the start.
  std::vector<int> bond_start_;
  std::vector<Bond> bonds_;  // while building only
  std::vector<Index> bond_other_;
  std::vector<Eigen::Vector3f> bond_c_, bond_c_reverse_, bond_x0_;  // c_ij, c_ji, X_ij
  std::vector<float> bond_w_;
  std::vector<int> bond_reverse_;  // the bond j -> i (-1: none)
  std::vector<char> bond_intact_;  // 0 once broken, for good
  std::vector<int> broken_of_id_;  // broken bonds of each id
  std::size_t broken_total_ = 0;   // bonds (pairs) broken so far
  std::size_t next_cut_ = 0;       // the first timed cut not applied yet
  int ruptured_in_step_ = 0;       // bonds broken by strain in this step, and their midpoints
  Vec3 ruptured_sum_ = Vec3::Zero();
  std::vector<PendingEvent> pending_;  // cuts of this step, emitted at its end
  std::vector<double> n_reference_, trace_calibration_, laplacian_coefficient_;
  // energy()'s (implicit integrator).
  double volume_ = 0.0;                                  // V = l0^d
  std::vector<Vec3> reference_position_;                 // X_i (double precision)
  std::vector<double> reference_laplacian_coefficient_;  // a_i before any refit
  std::vector<double> damping_coefficient_;    // rho_i a_i (D_ij = nu_d V w (.._i + .._j) / 2)
  std::vector<double> hourglass_coefficient_;  // C_i = hourglass E V / (2 n0)
  std::vector<Index>
      stress_material_;      // whose E and nu an id's stress uses (anchors: a neighbour's)
  std::vector<char> moves_;  // solid (1) or anchor (0)
  std::vector<Vec3> gradient_weight_sum_;  // sum_j c_ij per id (refitted with c)
  // Per id, recomputed each sub-step.
  std::vector<Index> index_of_id_;
  std::vector<Vec3> position_of_id_, velocity_of_id_;
  std::vector<Mat3> deformation_, piola_;  // F_i and P_i
  std::vector<Mat3> energy_gradient_f_;    // energy(): dE/dF_i, V P_i and the hourglass's share
};

}  // namespace mps
