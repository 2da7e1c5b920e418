#pragma once
// Newtonian viscosity nu * lap(u) of Eq. 15, explicit, with the MPS Laplacian (Eq. 21).
// Wall and dummy neighbours carry the wall's velocity, which gives the no-slip condition.
#include <memory>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/scene/param_reader.hpp"

namespace mps {

class Viscosity : public Effect {
 public:
  static std::unique_ptr<Effect> create(const ParamReader& params, World& world);

  std::string name() const override { return "viscosity"; }
  void add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) override;
  // Explicit diffusion with the MPS Laplacian is stable for dt < lambda / (2 d nu); we keep half.
  TimeStepLimit time_step_limit(const World& world) const override;
};

}  // namespace mps
