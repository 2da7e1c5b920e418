#pragma once
// The interface of every non-pressure effect (gravity, viscosity, and next: surface tension,
// viscoelastic stress, elasticity, contact, rupture/bleeding, inflow/outflow). An effect exists
// only if the scene lists it (see EffectRegistry). It may
//  - own per-particle state (add fields to Particles in its constructor, permuted with the rest),
//  - add explicit accelerations before the pressure step (Fig. 2, "explicit terms"),
//  - bound the time step,
//  - update its state and emit events after the pressure correction.
#include <limits>
#include <string>
#include <vector>

#include "mps_sim/mps/operators.hpp"
#include "mps_sim/sim/events.hpp"
#include "mps_sim/sim/world.hpp"

namespace mps {

struct TimeStepLimit {
  double dt = std::numeric_limits<double>::infinity();
  std::string reason;  // which limit, e.g. "viscous"
};

struct EffectContext {
  World& world;
  const MpsOperators& ops;  // neighbours of this step
  double dt;
};

class Effect {
 public:
  virtual ~Effect() = default;
  virtual std::string name() const = 0;

  // Adds this effect's acceleration to acc (one entry per particle, already sized and zeroed).
  virtual void add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) {
    (void)ctx;
    (void)acc;
  }
  // The largest time step this effect allows now (infinite if it sets none).
  virtual TimeStepLimit time_step_limit(const World& world) const {
    (void)world;
    return {};
  }
  // Called after the pressure correction of each step.
  virtual void end_step(const EffectContext& ctx, EventLog& events) {
    (void)ctx;
    (void)events;
  }
};

}  // namespace mps
