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
// The solid is advanced in sub-steps (Stepper::advance_solids): this effect bounds the sub-step
// by the longitudinal wave speed, dt_s = courant l0 / sqrt((lambda + 2G) / rho).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/scene/param_reader.hpp"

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
  };

  // Particle fields: the bonded id (-1: not bonded), and two output fields for ParaView/RViz.
  static constexpr const char* kBondId = "elastic_id";
  static constexpr const char* kVonMises = "von_mises_stress";  // Pa (Cauchy stress)
  static constexpr const char* kStrain = "equivalent_strain";   // von Mises equivalent strain

  Elasticity(World& world, Settings settings);
  static std::unique_ptr<Effect> create(const ParamReader& params, World& world);

  std::string name() const override { return "elasticity"; }
  void add_solid_acceleration(const SolidContext& ctx, std::vector<Vec3>& acc) override;
  TimeStepLimit solid_time_step_limit(const World& world) const override;

 private:
  struct Bond {
    Index other;  // bonded id of the neighbour
    Vec3 X;       // reference X_j - X_i
    double w;     // reference weight w(|X|)
    Vec3 c;       // gradient weight c_ij
    int reverse;  // index of the bond j -> i
  };
  void gradient_weights(Index k, int d);
  void build_bonds(World& world, const NeighborSearch& neighbors);
  void update_deformation(World& world, bool outputs);

  Settings settings_;
  // Per bonded id (CSR bonds): the reference configuration, fixed at the start.
  std::vector<int> bond_start_;
  std::vector<Bond> bonds_;  // while building only
  std::vector<Index> bond_other_;
  std::vector<Eigen::Vector3f> bond_c_, bond_c_reverse_, bond_x0_;  // c_ij, c_ji, X_ij
  std::vector<float> bond_w_;
  std::vector<double> n_reference_, trace_calibration_, laplacian_coefficient_;
  std::vector<Index>
      stress_material_;      // whose E and nu an id's stress uses (anchors: a neighbour's)
  std::vector<char> moves_;  // solid (1) or anchor (0)
  // Per id, recomputed each sub-step.
  std::vector<Index> index_of_id_;
  std::vector<Vec3> position_of_id_;
  std::vector<Mat3> deformation_, piola_;  // F_i and P_i
};

}  // namespace mps
