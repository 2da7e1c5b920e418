#pragma once
// The interface of every non-pressure effect (gravity, viscosity, viscoelastic stress, elasticity,
// contact, and the thread-break detector, which only watches; next: surface tension,
// rupture/bleeding, inflow/outflow). An effect exists only if the scene lists it (see
// EffectRegistry). It may
//  - own per-particle state (add fields to Particles in its constructor, permuted with the rest),
//  - add explicit accelerations before the pressure step (Fig. 2, "explicit terms"),
//  - act on elastic solids in the sub-steps the stepper runs inside each fluid step (stiff solids
//    need a much smaller step than the fluid; see Stepper::advance_solids),
//  - bound the time step (and the solid sub-step),
//  - update its state and emit events after the pressure correction.
#include <limits>
#include <string>
#include <vector>

#include "mps_sim/core/events.hpp"
#include "mps_sim/core/world.hpp"
#include "mps_sim/mps/operators.hpp"

namespace mps {

// Field of fluid particles, optional: an effect sets it to 1 on particles that leave the simulation
// through it (the air of a burst bubble, an outlet); the Stepper removes them after the step.
inline constexpr const char* kRelease = "release";

struct TimeStepLimit {
  double dt = std::numeric_limits<double>::infinity();
  std::string reason;  // which limit, e.g. "viscous"
};

struct EffectContext {
  World& world;
  const MpsOperators& ops;  // neighbours of this step
  double dt;
};

// One solid sub-step: the world holds the positions and velocities at its start; neighbours are
// those of the fluid step (their skin covers the motion within it).
struct SolidContext {
  World& world;
  const NeighborSearch& neighbors;
  double dt;       // the sub-step
  double step_dt;  // the fluid step it belongs to
  int substep;     // 0 for the first sub-step of a step (particles are not reordered within one)
  int substeps;    // sub-steps in this step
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
  // Adds this effect's acceleration on solid particles (kind Solid) for one solid sub-step.
  virtual void add_solid_acceleration(const SolidContext& ctx, std::vector<Vec3>& acc) {
    (void)ctx;
    (void)acc;
  }
  // The largest solid sub-step this effect allows (infinite if it sets none).
  virtual TimeStepLimit solid_time_step_limit(const World& world) const {
    (void)world;
    return {};
  }
  // Called after the pressure correction of each step.
  virtual void end_step(const EffectContext& ctx, EventLog& events) {
    (void)ctx;
    (void)events;
  }
  // The scalar particle fields that hold this effect's state: a particle shift carries them to
  // the particle's new place (mps/particle_shifting.hpp) unless the scene lists its own.
  virtual std::vector<std::string> carried_fields() const { return {}; }
  // The scalar particle fields holding a pressure this effect prescribes on the free surface
  // (Laplace's, the polymer's n.tau.n): the pressure projection holds free-surface particles at
  // their sum and solves for the capillary pressure (pressure/capillary_pressure.hpp).
  virtual std::vector<std::string> surface_pressure_fields() const { return {}; }
  // The uniform acceleration this effect gives every moving particle (gravity; zero for the
  // others): the automatic domain leaves room for a jet thrown against it.
  virtual Vec3 uniform_acceleration() const { return Vec3::Zero(); }
};

}  // namespace mps
