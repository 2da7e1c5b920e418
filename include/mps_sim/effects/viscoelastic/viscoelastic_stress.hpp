#pragma once
// The viscoelastic effect (section 5 of the chapter, Eq. 32-38): every particle of the listed
// fluid materials carries a polymer stress tau_v, advanced by a constitutive model (UCM,
// Giesekus Eq. 35, Larson Eq. 36, Phan-Thien-Tanner; constitutive_model.hpp) under its velocity
// gradient, and the fluid feels div tau_v (Eq. 32).
//  - L_i = grad u at i (Eq. 38) from the neighbour sum S_i = sum_j (u_j - u_i) e_ij^T,
//    e_ij = w_ij r_ij / r_ij^2, over every neighbour: times M_i^-1, M_i = sum_j w_ij r_ij r_ij^T /
//    r_ij^2 (velocity_gradient: renormalised, the default; renormalisation.hpp), exact for a
//    linear velocity however few or irregular the neighbours, or times d / n0 (velocity_gradient:
//    mps, Eq. 19), exact on a full lattice only (in a thread a few particles across the plain
//    gradient sees a fraction of the strain rate: unit_viscoelastic_velocity_gradient). Wall,
//    tool and dummy neighbours take the no-slip mirror of i's velocity (no_slip_mirror.hpp), as
//    in the solvent's Laplacian, so that the shear flow beside a wall is seen whole.
//  - tau_v at i advances by RK4 steps of the model's ODE with L_i held over the step, as many as
//    keep |L_i| h <= 0.5 (one while the flow is smooth); a state that comes out non-finite is
//    kept, so that the Stepper's checks see it and roll the step back or report it.
//  - div tau_v (Eq. 32) from the sums dtau_i = sum_j (tau_j - tau_i) e_ij over the neighbours that
//    carry stress, times their M^-1 (stress_divergence: renormalised, the default, except next
//    to a free surface: see below) or d / n0 (mps). Walls, tools and other materials carry the
//    carriers' stress extended linearly: the polymer stress has no condition at a wall, and the
//    first layers beside a wall must pass the wall shear stress on (stress_divergence in the
//    .cpp has the reasoning).
//  Both operators are renormalised by default because a flow does not keep the lattice: in a
//  channel the particle rows slide past each other, and on the sheared lattice the plain sums
//  miss a few % of the shear rate and of the stress gradient. With the plain ones a 20-particle
//  Oldroyd-B channel (the polymer 90 % of the viscosity) flows 6 % too fast at l0 = h/10 and
//  h/20 alike; renormalised, within 1 % and falling with l0 (validation_viscoelastic_channel).
// The solvent part tau_s = 2 mu_s D of Eq. 33-34 is the material's own viscosity (the
// `viscosity` effect): list both for a solvent + polymer fluid.
// Scene keys: model (ucm | giesekus | larson | ptt), relaxation_time (lambda, s),
// polymer_viscosity (mu0, Pa s), alpha (Giesekus), zeta and modulus G (Larson), epsilon (PTT),
// materials (default: every fluid), formulation: stress (default: tau_v is integrated as it
// stands) or log_conformation (log_conformation.hpp: psi = log(I + tau/G) is integrated and kept
// in the fields psi_xx..psi_yz, so the conformation stays positive definite at any Weissenberg
// number; tau_v is derived from it every step), velocity_gradient and stress_divergence
// (renormalised | mps, see above), surface_traction (default none, see below).
// Free surfaces: a particle on a free surface (the number density of its neighbours, walls and
// tools included, below 0.9 n0) takes the plain difference form, sum_j (tau_j - tau_i) e_ij,
// which treats the empty space beyond the surface as if it carried tau_i (zero normal gradient):
// by default (surface_traction: none) a surface particle feels no pull from the stress of its
// neighbours, so a stretched thread transmits no tension across a gap that opens between
// particle layers. With surface_traction: symmetric the empty space carries no stress (the
// traction-free surface of the continuum): div tau_i = sum_j (tau_i + tau_j) e_ij, the symmetric
// form (each pair's forces are equal and opposite), i.e. the difference form (walls, tools and
// their inner particles carrying the extended stress) plus 2 tau_i sum_j e_ij over every
// particle j. The second sum is zero inside a full neighbourhood; at a surface it is -n delta,
// and the factor 2 adds the half of the stress jump that the empty side, which has no particles,
// would contribute: the end of a block in tension T is pulled inward by T per area
// (unit_viscoelastic_surface_traction; with factor 1: T / 2). A particle at the end of a
// stretched thread is pulled back along it.
// surface_traction: pressure keeps the difference form and holds each free-surface particle's
// pressure at p = n.tau_i.n instead (plus Laplace's gamma kappa, if surface tension is on): the
// normal part of the traction-free condition (-p I + tau).n = -gamma kappa n, n the outward
// normal, set on the surface the way the Laplace pressure is (the field kPolymerSurfacePressure,
// which the pressure equation adds to surface tension's; the projection's capillary pressure
// carries it inside). n = s / |s|, s = sum_j (x_i - x_j) w_ij / r_ij^2 over every neighbour
// (dummies too); where the neighbourhood is nearly symmetric (|s| < 0.1 sum_j w_ij / r_ij) n is
// undefined and the mean normal stress tr(tau) / d stands in. The solvent's normal stress is not
// included, and the tangential part of the condition is left to the difference form (no jump).
// Where the free surface meets a wall, the wall and tool particles outside the pressure equation
// take the weight-averaged n.tau.n of their polymer neighbours as their prescribed pressure
// (wall_surface_pressure: true, the default; false gives them 0, which pulls the fluid's contact
// line into the wall: see wall_surface_pressure in the .cpp).
// artificial_stress: eps (default 0: none). The symmetric form attracts two particles that a
// tensile stress pulls apart the more, the closer they are (its pair force grows with the weight):
// the tensile instability of particle methods (Swegle et al. 1995). In the spinnability scene's
// free surface, where no pressure resists it, the two middle layers of a slowly stretched thread
// pair up across its middle plane (0.42 l0 apart at 0.17 s of the 0.018 m/s pull) until the run
// blows up. With eps > 0, Monaghan's artificial stress (2000; Gray, Monaghan & Swift 2001) adds
// to each pair of stress-carrying particles a repulsion f^4 (R_i + R_j) e_ij, f = w(r_ij) / w(l0),
// R_i = -eps times the tensile part of tau_i (its positive principal stresses with their
// directions): it falls off fast beyond l0 and grows fast below (f^4 = 71 at 0.5 l0).
// Time step: the polymer's stress waves, dt <= 0.5 l0 / sqrt((mu0 / lambda + |tau|max) / rho)
// (a stretched polymer stiffens with its tension), and 0.5 lambda.
#include <array>
#include <memory>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/effects/viscoelastic/constitutive_model.hpp"
#include "mps_sim/pressure/capillary_pressure.hpp"

namespace mps {

class ViscoelasticStress : public Effect {
 public:
  // Particle fields of the six independent components of tau_v (Pa).
  static constexpr const char* kFields[6] = {"tau_xx", "tau_yy", "tau_zz",
                                             "tau_xy", "tau_xz", "tau_yz"};
  // The same for psi = log c in the log-conformation formulation.
  static constexpr const char* kLogFields[6] = {"psi_xx", "psi_yy", "psi_zz",
                                                "psi_xy", "psi_xz", "psi_yz"};
  // Field of the polymer surface pressure n.tau.n (surface_traction: pressure), the normal stress
  // a free-surface particle's pressure must balance for the traction-free surface
  // (-p I + tau).n = 0 (Pa): a prescribed surface pressure (pressure/capillary_pressure.hpp).
  static constexpr const char* kPolymerSurfacePressure = "polymer_surface_pressure";
  enum class Formulation { Stress, LogConformation };
  // The free surface: none (difference form), symmetric (surface_traction: symmetric), or the
  // pressure n.tau.n held on it (surface_traction: pressure).
  enum class SurfaceTraction { None, Symmetric, Pressure };
  enum class Model { UpperConvectedMaxwell, Giesekus, Larson, PhanThienTanner };
  // An operator of the effect (the velocity gradient L, the stress divergence div tau): the plain
  // MPS sum, or renormalised (see the header comment).
  enum class Operator { Mps, Renormalised };

  struct Settings {
    Model model = Model::UpperConvectedMaxwell;
    double relaxation_time = 0.0;    // lambda (s)
    double polymer_viscosity = 0.0;  // mu0 (Pa s)
    double alpha = 0.0;              // Giesekus mobility (Eq. 35)
    double zeta = 0.0;               // Larson (Eq. 36)
    double modulus = 0.0;            // Larson's G (Pa)
    double epsilon = 0.0;            // Phan-Thien-Tanner
    std::vector<char> materials;     // per material: carries polymer stress
    Formulation formulation = Formulation::Stress;
    SurfaceTraction surface_traction = SurfaceTraction::None;
    double artificial_stress = 0.0;     // Monaghan's eps (0: none)
    bool wall_surface_pressure = true;  // surface_traction: pressure only
    Operator velocity_gradient = Operator::Renormalised;
    Operator stress_divergence = Operator::Renormalised;
  };
  // The constitutive model the settings name.
  static std::unique_ptr<ConstitutiveModel> make_model(const Settings& settings);

  ViscoelasticStress(World& world, const Settings& settings);

  ViscoelasticStress(World& world, std::unique_ptr<ConstitutiveModel> model,
                     std::vector<char> carries_stress, Formulation formulation,
                     SurfaceTraction surface_traction = SurfaceTraction::None,
                     double artificial_stress = 0.0);

  std::string name() const override { return "viscoelasticity"; }
  void add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) override;
  TimeStepLimit time_step_limit(const World& world) const override;
  // The integrated state: tau, or psi alone in the log-conformation formulation (tau is derived
  // from it; a Taylor step of tau's own components can leave the positive-definite cone).
  std::vector<std::string> carried_fields() const override;
  std::vector<std::string> surface_pressure_fields() const override;

  // The six stress fields, looked up once per use (not per particle).
  using Fields = std::array<std::vector<double>*, 6>;
  static Fields fields(Particles& p, const char* const (&names)[6] = kFields);
  // The symmetric tensor of particle i held in six fields (tau_v, or psi).
  static Mat3 tensor(const Fields& f, std::size_t i);

 private:
  static void store(const Fields& f, std::size_t i, const Mat3& tau);
  bool carries(const Particles& p, Index i) const {
    return moves_freely(p.kind[i]) && carries_[p.material[i]];
  }

  // tau_i at the start of the step; psi_i too in the log-conformation formulation.
  void load_state(const Particles& p, const Fields& tau, const Fields& psi);
  // n.tau.n at particle i with s = sum_j (x_i - x_j) w_ij / r_ij^2 and the bound sum_j w_ij / r_ij
  // of |s| (surface_traction: pressure), in d dimensions.
  double normal_stress(Index i, const Vec3& s, double bound, int d) const;
  // surface_traction: pressure: each wall, tool or solid particle's prescribed surface pressure,
  // the weight-averaged n.tau.n of its stress-carrying neighbours (0 without any).
  void wall_surface_pressure(const EffectContext& ctx, std::vector<double>& surface_pressure) const;
  // div tau_i (Eq. 32) from tau's neighbour sums dtau[c] = sum_j (tau_j - tau_i) e_ij,c over the
  // stress carriers, the renormalisation matrices over every neighbour and over the carriers, and
  // the plain gradient's d / n0 (coef), renormalised or plain; see the .cpp.
  static Vec3 stress_divergence(const std::array<Mat3, 3>& dtau, const Mat3& m_all,
                                const Mat3& m_carriers, double coef, int dimension,
                                bool renormalised);
  // Advances the state of particle i (from tau_[i] or psi_[i]) over dt under grad_u.
  void advance(Index i, const Mat3& grad_u, double dt);

  std::unique_ptr<ConstitutiveModel> model_;
  Formulation formulation_;
  SurfaceTraction surface_traction_;    // what the empty space beyond a free surface carries
  double artificial_stress_;            // Monaghan's eps (0: none)
  std::vector<char> carries_;           // per material
  std::vector<Mat3> tau_, psi_, next_;  // scratch; next_ is tau or psi after the step
  std::vector<Mat3> tensile_;           // -eps times the tensile part of tau_ (artificial stress)
  // surface_traction: pressure: walls beside the polymer's free surface take its n.tau.n
  // (wall_surface_pressure key, default true; false: 0, as before).
  bool wall_surface_pressure_ = true;
  // velocity_gradient: renormalised (default): L_i = S_i M_i^-1 (renormalisation.hpp) where
  // M_i is well-conditioned, the plain MPS gradient elsewhere; mps: the plain one everywhere.
  bool renormalised_gradient_ = true;
  // stress_divergence: renormalised (default) or mps, the two forms of stress_divergence.
  bool renormalised_divergence_ = true;
  double largest_stress_ = 0.0;  // max |tau| after the last step, for the time-step limit
};

}  // namespace mps
