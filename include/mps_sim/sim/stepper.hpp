#pragma once
// The MPS algorithm of Fig. 2, one time step at a time. The Stepper orchestrates; each stage is
// its own unit:
//   neighbours (NeighborSearch) -> explicit terms (every listed effect) -> elastic solids in
//   sub-steps -> temporary velocity and position -> particle collision (ParticleCollision)
//   -> n*, free surface, pressure Poisson equation (Eq. 28), its solve and the corrected u and r
//   (PressureProjection) -> particle shifting (optional) -> tool wrenches -> effects' end of step.
// A step that produces NaN/Inf or an exploding velocity is rolled back and retried with half the
// time step; the rollback is reported as an event.
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "mps_sim/core/events.hpp"
#include "mps_sim/core/world.hpp"
#include "mps_sim/effects/pipeline.hpp"
#include "mps_sim/mps/neighbor_search.hpp"
#include "mps_sim/mps/particle_shifting.hpp"
#include "mps_sim/pressure/pressure_projection.hpp"
#include "mps_sim/sim/particle_collision.hpp"
#include "mps_sim/sim/time_step.hpp"
#include "mps_sim/sim/tool_wrench.hpp"

namespace mps {

struct StepperSettings {
  TimeStepSettings time_step;
  PressureSettings pressure;
  CollisionSettings collision;
  NeighborSettings neighbors;
  StabilitySettings stability;
  ShiftingSettings shifting;
};

// Wall-clock seconds spent in each phase (accumulated by the stepper).
struct PhaseTimes {
  double neighbors = 0, explicit_terms = 0, solids = 0, ppe_assembly = 0, ppe_solve = 0,
         correction = 0;
  // Building display surfaces (ParticleSurface, OpenVDB), filled by SimulationRun per frame, not
  // by the stepper: it is output, not stepping, so total() leaves it out (total() stays the time
  // of the step's own phases, comparable with or without surfaces).
  double surface = 0;
  double total() const {
    return neighbors + explicit_terms + solids + ppe_assembly + ppe_solve + correction;
  }
  PhaseTimes& operator+=(const PhaseTimes& o);
};

struct StepReport {
  double dt = 0.0;
  std::string dt_bound;  // which limit set dt: "fixed", "courant", "viscous", "max_dt", ...
  int rollbacks = 0;
  int solver_iterations = 0;
  double solver_residual = 0.0;
  bool solver_converged = true;
  double max_density_error = 0.0;  // max |n* - n0| / n0 over interior fluid particles
  double max_speed = 0.0;
  std::string failure;                 // why the last attempt was rolled back (empty if none was)
  std::size_t particles_left = 0;      // fluid and elastic particles removed: they left the domain
  std::size_t particles_released = 0;  // removed because an effect released them (burst air)
  int solid_substeps = 0;              // elastic sub-steps inside this step (0: no solids)
  int solid_iterations = 0;            // implicit solid: L-BFGS iterations of this step
  double solid_residual = 0.0;         // implicit solid: its final relative force residual
  PhaseTimes phase;
};

class ImplicitSolid;

class SimulationFailure : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Stepper {
 public:
  Stepper(World& world, Pipeline pipeline, StepperSettings settings);
  ~Stepper();

  // Advances the world by one step of at most max_dt (to land on a sync time). Throws
  // SimulationFailure (state restored) if even the smallest step fails.
  StepReport step(double max_dt = std::numeric_limits<double>::infinity());

  const Pipeline& pipeline() const { return pipeline_; }
  const StepperSettings& settings() const { return settings_; }
  EventLog& events() { return events_; }
  const EventLog& events() const { return events_; }
  const PhaseTimes& total_phase_times() const { return total_; }
  const NeighborSearch& neighbors() const { return neighbors_; }
  // How often the neighbour lists were built (they are reused while valid; see advance()).
  std::size_t neighbor_builds() const { return neighbor_builds_; }
  // The time step the next step would take, and the limit that binds it.
  TimeStepLimit next_time_step() const;

 private:
  bool advance(double dt, StepReport& report);
  void remove_escaped(StepReport& report);
  // Builds the lists, first sorting the particle storage by cell if reorder is set.
  void build_neighbors(bool reorder);
  // The largest distance a particle moved from `before` (same layout; infinite if a position is
  // not finite). Lists hold all pairs within re_max + skin: valid while no particle moved more
  // than skin / 2 from built_at_.
  double displacement_since(const std::vector<Vec3>& before) const;
  // The lists hold every pair within re_max now: same layout, nobody moved skin / 2 (false if a
  // position is not finite).
  bool lists_still_valid() const;
  // The solids (and walls, tools) from t to t + dt: explicit sub-steps, or one implicit step.
  // False if the implicit step failed (report.failure says why).
  bool advance_solids(double dt, StepReport& report);
  void move_explicitly(double dt, const std::vector<Vec3>& acc, bool move_walls);
  void record_pressure_kick(double dt);  // the correction's displacement of an implicit solid
  bool state_is_sane(double dt, StepReport& report) const;

  World& world_;
  Pipeline pipeline_;
  StepperSettings settings_;
  std::unique_ptr<ImplicitSolid> implicit_solid_;  // elasticity integrator: implicit (else null)
  NeighborSearch neighbors_;
  std::vector<std::uint8_t> fixed_;  // per particle: a fixed wall's (never moves)
  PressureProjection projection_;  // n*, surface, PPE, solve, correction (Eq. 27-28)
  ParticleCollision collision_;    // after the explicit move
  ToolWrenchMeasurement wrench_;   // after the correction: the fluid's and the contacts' push
  ParticleShifting shifting_;      // opt-in (scene key shifting), after the position correction
  std::vector<Vec3> built_at_;     // positions at the last neighbour build
  std::vector<Vec3> step_start_;   // positions at the start of this step (after any reorder)
  std::uint64_t built_layout_ = ~std::uint64_t{0};  // the particles' layout then (none yet)
  std::size_t neighbor_builds_ = 0;
  std::vector<Vec3> acc_;
  std::vector<Vec3> solid_acc_;
  ToolSet last_good_tools_;
  Particles last_good_;  // state before the step, for rollback (effect fields included)
  EventLog events_;
  PhaseTimes total_;
  double dt_scale_ = 1.0;  // < 1 after a rollback, recovers by 10 % per good step
  bool has_solids_;        // the scene has elastic solids (sub-stepped)
};

}  // namespace mps
