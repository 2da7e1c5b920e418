#pragma once
// Newtonian viscosity nu * lap(u) of Eq. 15, explicit, with the MPS Laplacian (Eq. 21).
// No-slip at walls and tools, two ways (scene key `no_slip`):
//  - "mirror" (default): a wall neighbour j at depth d_j behind the wall takes the velocity
//    u_w - (d_j / d_i)(u_i - u_w), the linear extrapolation of i's velocity through the wall
//    (Morris, Fox & Zhu 1997), d_i being i's distance to the wall (min over wall neighbours of
//    |r_ij| - d_j), the ratio capped at 1.5 + ...; this puts the no-slip plane on the wall surface.
//  - "wall_velocity": wall neighbours carry the wall velocity itself (Koshizuka's sample code);
//    simpler, but the effective wall then lies about half a layer further out (a slip of ~15 %
//    of u_max in a 20-particle Poiseuille channel, measured).
#include <memory>

#include "mps_sim/effects/effect.hpp"

namespace mps {

class Viscosity : public Effect {
 public:
  enum class NoSlip { Mirror, WallVelocity };
  struct Settings {
    NoSlip no_slip = NoSlip::Mirror;
  };
  explicit Viscosity(const Settings& settings) : mirror_(settings.no_slip == NoSlip::Mirror) {}

  std::string name() const override { return "viscosity"; }
  void add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) override;
  // Explicit diffusion with the MPS Laplacian is stable for dt < lambda / (2 d nu); we keep half.
  TimeStepLimit time_step_limit(const World& world) const override;

 private:
  bool mirror_;
};

}  // namespace mps
