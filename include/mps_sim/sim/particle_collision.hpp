#pragma once
// The position-correction stage after the explicit move (Koshizuka's particle collision): pairs
// of particles closer than a collision distance that still approach exchange momentum, and, as
// an option, fluid particles that overlap a wall or tool are moved out of it.
#include <vector>

#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/neighbor_search.hpp"

namespace mps {

struct CollisionSettings {
  bool enabled = true;    // particle collision of Koshizuka's sample code
  double distance = 0.5;  // in units of l0
  // Fluid against elastic-solid particles (l0): a three-particle vessel wall, stretched, opens
  // gaps a blood particle can pass at about 0.7 l0 from the wall particles on either side.
  double solid_distance = 0.8;
  // Between two particles of a fluid lighter than the scene's heaviest (air in water), l0; 0:
  // `distance`. The light phase has no minimum-pressure stabiliser (multiphase_gradient:
  // pairwise) and its particles pair up; 0.7 keeps the 1000:1 bubble whole (measured).
  double light_distance = 0.0;
  double restitution = 0.2;  // coefficient of restitution
  // A fluid particle closer than `distance` to a wall or tool particle is moved out to that
  // distance (default false: only approaching pairs are treated, by velocity). A pair at rest in
  // tension is not approaching, and its negative pressure draws it together (measured on the
  // spinnability pulls, docs/viscoelasticity.md).
  bool wall_push_out = false;
};

class ParticleCollision {
 public:
  // Over world's particles and the step's neighbour lists (both outlive it); heaviest_fluid: the
  // largest fluid density (lighter fluids collide at light_distance).
  ParticleCollision(World& world, const NeighborSearch& neighbors, CollisionSettings settings,
                    double heaviest_fluid);

  // The collision (and the wall push-out if set) on the fluid particles; nothing unless enabled.
  void apply();
  const CollisionSettings& settings() const { return settings_; }

 private:
  void push_out_of_walls(double dc);

  World& world_;
  const NeighborSearch& neighbors_;
  CollisionSettings settings_;
  double heaviest_fluid_;
  std::vector<Vec3> buffer_;  // scratch: the new velocities, then the push-out shifts
};

}  // namespace mps
