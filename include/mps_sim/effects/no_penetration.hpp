#pragma once
// No penetration of a wall by a fluid: a position correction after each step, against the intact
// lining of an elastic vessel or against the surface of a fixed wall.
// A wall only two particles thick, stretched by a tool, opens gaps of about l0 between its
// particles, and the pressure equation and the particle collision (which act on approaching
// pairs only, over one step) do not keep every blood particle from slipping through one: at
// l0 = 1.45 mm (the chapter's 2.9 mm wall two particles thick) a squeeze leaked about 6 % of the
// blood through the intact wall in 0.3 s (measured). The lining (VesselLining) knows which way is
// out at each of its particles, whatever the deformation: its area vector s_i (Nanson).
//
// For each blood particle b, the nearest lining particle s within re with an intact lining (no
// broken bond: at a breach the blood goes out freely) gives the plane through x_s with the outward
// unit normal n = s_s / |s_s|. The blood must stay `gap` inside it: if d = (x_b - x_s).n > -gap,
// b moves back by (d + gap) along -n and loses its outward velocity relative to the wall,
// (u_b - u_s).n > 0. This is the boundary condition u.n = u_wall.n on the lining, imposed on
// positions, like the wall push-out of fixed walls (collision.wall_push_out).
//
// A fixed wall (`wall` a fixed_wall material) gives the same plane at its surface particles, with
// the normal into the wall found once from its own particles (wall_surface.hpp): a 3D wall's
// first layer has holes wider than a fluid particle's collision distance, and a fast particle
// driven into a corner slips through one (measured on the 3D dam break at l0 = 12.5 mm).
//
// Scene keys: material (the blood or any fluid), wall (an elastic_solid or a fixed_wall),
// closed_by (with an elastic wall: fixed_wall materials that close the lumen, optional), gap (in
// l0, default 0.5: a particle radius).
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/effects/vessel_lining.hpp"

namespace mps {

class NoPenetration : public Effect {
 public:
  struct Settings {
    Index blood = -1;              // material index of the blood (the fluid held in)
    Index wall = -1;               // material index of the vessel wall, or of a fixed wall
    std::vector<Index> closed_by;  // fixed walls that close an elastic wall's lumen
    double gap = 0.5;              // in units of l0
  };
  NoPenetration(World& world, Settings settings);

  std::string name() const override { return "no_penetration"; }
  void end_step(const EffectContext& ctx, EventLog& events) override;
  std::size_t corrections() const { return corrections_; }  // blood particles moved back so far

 private:
  Settings settings_;
  std::optional<VesselLining> lining_;  // an elastic wall; a fixed wall has its surface normals
  std::vector<Vec3> area_, shift_;      // per particle, this step
  std::size_t corrections_ = 0;
};

}  // namespace mps
