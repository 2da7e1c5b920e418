#pragma once
// Time-step rule: fixed, or adaptive from the Courant number and the limits of active effects.
#include <string>

#include "mps_sim/core/world.hpp"
#include "mps_sim/effects/pipeline.hpp"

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

struct NeighborSettings {
  double skin = 0.3;          // extra search radius in units of l0; lists are reused while valid
  int reorder_interval = 10;  // sort particle storage by cell every N steps (0 = never)
};

// The step the rule allows now: the fixed dt, or the adaptive one (the Courant number on the
// fastest fluid, solid or tool particle, and every effect's own limit, at most dt), with its
// reason.
TimeStepLimit time_step_limit(const World& world, const Pipeline& pipeline,
                              const TimeStepSettings& settings);

}  // namespace mps
