#pragma once
// The viscoelastic effect (section 5 of the chapter, Eq. 32-38): every particle of the listed
// fluid materials carries a polymer stress tau_v, advanced by a constitutive model (UCM,
// Giesekus Eq. 35, Larson Eq. 36, Phan-Thien-Tanner; constitutive_model.hpp) under its velocity
// gradient, and the fluid feels div tau_v (Eq. 32).
//  - L_i = grad u at i (Eq. 38) by the MPS gradient (Eq. 19) of each velocity component over
//    all neighbours with a velocity (fluid, walls and tools: their velocity is the no-slip value).
//  - tau_v at i advances one RK4 step of the model's ODE with L_i held over the step.
//  - div tau_v by the MPS gradient of each row of tau over the neighbours that carry stress; a
//    wall or another material counts as tau_j = tau_i (no stress jump at a wall).
// The solvent part tau_s = 2 mu_s D of Eq. 33-34 is the material's own viscosity (the
// `viscosity` effect): list both for a solvent + polymer fluid.
// Scene keys: model (ucm | giesekus | larson | ptt), relaxation_time (lambda, s),
// polymer_viscosity (mu0, Pa s), alpha (Giesekus), zeta and modulus G (Larson), epsilon (PTT),
// materials (default: every fluid).
// Time step: the polymer's stress waves, dt <= 0.5 l0 / sqrt((mu0 / lambda + |tau|max) / rho)
// (a stretched polymer stiffens with its tension), and 0.5 lambda.
#include <array>
#include <memory>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/effects/viscoelastic/constitutive_model.hpp"
#include "mps_sim/scene/param_reader.hpp"

namespace mps {

class ViscoelasticStress : public Effect {
 public:
  // Particle fields of the six independent components of tau_v (Pa).
  static constexpr const char* kFields[6] = {"tau_xx", "tau_yy", "tau_zz",
                                             "tau_xy", "tau_xz", "tau_yz"};

  ViscoelasticStress(World& world, std::unique_ptr<ConstitutiveModel> model, double mu0,
                     std::vector<char> carries_stress);
  static std::unique_ptr<Effect> create(const ParamReader& params, World& world);

  std::string name() const override { return "viscoelasticity"; }
  void add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) override;
  TimeStepLimit time_step_limit(const World& world) const override;

  // The six stress fields, looked up once per use (not per particle).
  using Fields = std::array<std::vector<double>*, 6>;
  static Fields fields(Particles& p);
  // tau_v of particle i.
  static Mat3 stress(const Fields& f, std::size_t i);

 private:
  static void store(const Fields& f, std::size_t i, const Mat3& tau);
  bool carries(const Particles& p, Index i) const {
    return moves_freely(p.kind[i]) && carries_[p.material[i]];
  }

  std::unique_ptr<ConstitutiveModel> model_;
  double mu0_;
  std::vector<char> carries_;     // per material
  std::vector<Mat3> tau_, next_;  // scratch
  double largest_stress_ = 0.0;   // max |tau| after the last step, for the time-step limit
};

}  // namespace mps
