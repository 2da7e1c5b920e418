#pragma once
// Time-step rule: fixed, or adaptive from the Courant number and the limits of active effects.
#include <string>

namespace mps {

struct TimeStepSettings {
  bool adaptive = false;
  double dt = 1e-3;      // fixed step, or the largest step when adaptive
  double courant = 0.2;  // adaptive: max|u| dt / l0 <= courant
  double min_dt = 1e-7;  // below this the step is declared failed
};

struct StabilitySettings {
  // After a step, max|u| dt / l0 above this (or any NaN/Inf) rolls the step back with half the dt.
  // 0.5: measured on the dam break, requested Courant numbers of 1 and 2 then complete (with
  // rollbacks), while a bound of 1.0 lets the impact on the far wall blow up.
  double max_courant = 0.5;
  double max_speed = 1e3;  // m/s, a hard bound on any particle speed (set a physical one per scene)
  int max_rollbacks = 8;
};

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

struct NeighborSettings {
  double skin = 0.3;          // extra search radius in units of l0; lists are reused while valid
  int reorder_interval = 10;  // sort particle storage by cell every N steps (0 = never)
};

}  // namespace mps
