#include "mps_sim/sim/stepper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "mps_sim/effects/elasticity/implicit_solid.hpp"
#include "mps_sim/mps/operators.hpp"

namespace mps {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

PhaseTimes& PhaseTimes::operator+=(const PhaseTimes& o) {
  neighbors += o.neighbors;
  explicit_terms += o.explicit_terms;
  solids += o.solids;
  ppe_assembly += o.ppe_assembly;
  ppe_solve += o.ppe_solve;
  correction += o.correction;
  surface += o.surface;
  return *this;
}

namespace {

// The shifting settings with the fields it carries: the scene's list, or every effect's state.
ShiftingSettings with_carried_fields(ShiftingSettings s, const Pipeline& pipeline) {
  if (!s.fields_from_effects) return s;
  s.fields.clear();
  for (const auto& e : pipeline) {
    for (auto& f : e->carried_fields()) s.fields.push_back(std::move(f));
  }
  return s;
}

// The fields whose sum free-surface particles are held at: every effect's, in pipeline order.
std::vector<std::string> surface_pressure_fields(const Pipeline& pipeline) {
  std::vector<std::string> fields;
  for (const auto& e : pipeline) {
    for (auto& f : e->surface_pressure_fields()) fields.push_back(std::move(f));
  }
  return fields;
}

}  // namespace

Stepper::Stepper(World& world, Pipeline pipeline, StepperSettings settings)
    : world_(world),
      pipeline_(std::move(pipeline)),
      settings_(std::move(settings)),
      implicit_solid_(ImplicitSolid::create(world_, pipeline_)),
      projection_(world_, neighbors_, settings_.pressure, surface_pressure_fields(pipeline_)),
      collision_(world_, neighbors_, settings_.collision, projection_.heaviest_fluid()),
      shifting_(with_carried_fields(settings_.shifting, pipeline_)),
      has_solids_(world_.count(ParticleKind::Solid) > 0) {}

Stepper::~Stepper() = default;

TimeStepLimit Stepper::next_time_step() const {
  TimeStepLimit limit = time_step_limit(world_, pipeline_, settings_.time_step);
  if (implicit_solid_ && settings_.time_step.adaptive) {
    const TimeStepLimit l = implicit_solid_->time_step_limit(world_);
    if (l.dt < limit.dt) limit = l;
  }
  if (dt_scale_ < 1.0) limit = {limit.dt * dt_scale_, "rollback"};
  return limit;
}

StepReport Stepper::step(double max_dt) {
  StepReport report;
  TimeStepLimit limit = next_time_step();
  if (max_dt < limit.dt) limit = {max_dt, "sync"};
  double dt = limit.dt;
  report.dt_bound = limit.reason;
  last_good_ = world_.particles;
  last_good_tools_ = world_.tools;
  while (!advance(dt, report)) {
    world_.particles = last_good_;
    world_.tools = last_good_tools_;
    ++report.rollbacks;
    std::ostringstream msg;
    msg << "step " << world_.step << " at t=" << world_.time << " s with dt=" << dt
        << " rolled back (" << report.failure << "), retrying with dt=" << dt / 2;
    events_.emit(world_.time, "rollback", msg.str());
    dt *= 0.5;
    dt_scale_ *= 0.5;
    report.dt_bound = "rollback";
    if (report.rollbacks > settings_.stability.max_rollbacks || dt < settings_.time_step.min_dt) {
      throw SimulationFailure("simulation failed at t=" + std::to_string(world_.time) +
                              " s: still unstable after " + std::to_string(report.rollbacks) +
                              " rollbacks (dt=" + std::to_string(dt) + " s; " + report.failure +
                              ")");
    }
  }
  // After a rollback the step grows back slowly (10 % per good step), so a requested Courant number
  // beyond what the scene tolerates settles near the largest stable step instead of oscillating.
  if (report.rollbacks == 0) dt_scale_ = std::min(1.0, dt_scale_ * 1.1);
  // Frequent rollbacks must not shrink later steps without bound: the reduction carried over
  // between steps stops at 1/16 (within one step, max_rollbacks halvings still apply).
  dt_scale_ = std::max(dt_scale_, 1.0 / 16.0);
  report.dt = dt;
  world_.time += dt;
  ++world_.step;
  remove_escaped(report);
  total_ += report.phase;
  return report;
}

void Stepper::remove_escaped(StepReport& report) {
  // A fluid particle that left the domain (a splash over a tank wall, falling for ever) is removed
  // and reported, never silently: left in, it would accelerate without bound and stretch the
  // neighbour grid over the whole fall. So is an elastic solid particle (debris of a ruptured or
  // cut wall, thrown out); the elasticity effect breaks whatever bonds it still had. Particles an
  // effect released (kRelease: the air of a burst bubble) go too; the effect reports them.
  auto& p = world_.particles;
  const auto escapes = [&](std::size_t i) {
    return (moves_freely(p.kind[i]) || p.kind[i] == ParticleKind::Solid) &&
           !world_.domain.contains(p.position[i]);
  };
  const std::vector<double>* release = p.has_field(kRelease) ? &p.scalar_field(kRelease) : nullptr;
  const auto released_by_effect = [&](std::size_t i) {
    return release != nullptr && (*release)[i] > 0.0;
  };
  std::size_t gone = 0, solids = 0, released = 0;
  Vec3 where = Vec3::Zero();
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (escapes(i)) {
      ++gone;
      solids += p.kind[i] == ParticleKind::Solid;
      where = p.position[i];
    } else if (released_by_effect(i)) {
      ++released;
    }
  }
  if (gone + released == 0) return;  // the usual step: nothing to remove, nothing allocated
  std::vector<bool> keep(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) keep[i] = !escapes(i) && !released_by_effect(i);
  p.keep_only(keep);
  report.particles_left += gone;
  report.particles_released += released;
  if (gone == 0) return;
  events_.emit(world_.time, "particles_left_domain",
               solids == 0
                   ? std::to_string(gone) + " fluid particle(s) left the domain and were removed"
                   : std::to_string(gone - solids) + " fluid and " + std::to_string(solids) +
                         " elastic particle(s) left the domain and were removed",
               where, static_cast<double>(gone));
}

bool Stepper::advance(double dt, StepReport& report) {
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  PhaseTimes& t = report.phase;

  // The lists (all pairs within re + skin when built) are reused from step to step while no
  // particle has moved half the skin since and the particles' layout is the same; the storage is
  // sorted by cell every reorder_interval steps, which rebuilds them.
  auto t0 = Clock::now();
  const int every = settings_.neighbors.reorder_interval;
  const bool reorder = every > 0 && world_.step % every == 0;
  if (reorder || !lists_still_valid()) build_neighbors(reorder);
  step_start_ = p.position;
  t.neighbors += seconds_since(t0);

  // Tools: velocities that bring them to their poses at t + dt. Then the explicit terms of every
  // listed effect, and the temporary velocity and position.
  t0 = Clock::now();
  world_.tools.prepare_step(world_, dt, events_);
  acc_.assign(n, Vec3::Zero());
  {
    const MpsOperators ops(world_, neighbors_);
    const EffectContext ctx{world_, ops, dt};
    for (auto& e : pipeline_) e->add_acceleration(ctx, acc_);
  }
  t.explicit_terms += seconds_since(t0);
  t0 = Clock::now();
  const bool solids_advanced = advance_solids(dt, report);
  t.solids += seconds_since(t0);
  if (!solids_advanced) return false;
  t0 = Clock::now();
  move_explicitly(dt, acc_, report.solid_substeps == 0);
  collision_.apply();
  t.explicit_terms += seconds_since(t0);

  t0 = Clock::now();
  // The farthest any particle moved in the explicit phase: checked before the neighbour rebuild,
  // which cannot bin NaN or runaway positions (diverging elastic sub-steps, for example).
  const double moved = displacement_since(step_start_);
  if (!std::isfinite(moved) || moved > settings_.stability.max_speed * dt) {
    report.failure = "a particle moved " + std::to_string(moved) +
                     " m in the explicit phase (faster than max_speed " +
                     std::to_string(settings_.stability.max_speed) + " m/s)";
    return false;
  }
  if (!lists_still_valid()) build_neighbors(false);
  t.neighbors += seconds_since(t0);

  PressureReport pressure;
  projection_.solve(dt, pressure);
  report.solver_iterations += pressure.solver_iterations;
  report.solver_residual = pressure.solver_residual;
  report.solver_converged = pressure.solver_converged;
  report.max_density_error = pressure.max_density_error;
  t.ppe_assembly += pressure.assembly_seconds;
  t.ppe_solve += pressure.solve_seconds;
  if (!report.solver_converged) {
    // A failed factorisation (matrix not positive definite) or a CG that did not reach its
    // tolerance: the pressure cannot be trusted, so the step is rolled back with a smaller dt.
    report.failure = projection_.solver_name() + " did not converge (residual " +
                     std::to_string(report.solver_residual) + ")";
    return false;
  }

  t0 = Clock::now();
  projection_.correct(dt);
  if (implicit_solid_) record_pressure_kick(dt);
  shifting_.shift(world_, neighbors_);  // the lists reach re_max + skin > the gradient radius
  if (world_.domain.any_periodic()) {
    for (auto& x : p.position) world_.domain.wrap(x);
  }
  if (!state_is_sane(dt, report)) return false;
  wrench_.measure(world_, neighbors_);
  {
    const MpsOperators ops(world_, neighbors_);
    const EffectContext ctx{world_, ops, dt};
    for (auto& e : pipeline_) e->end_step(ctx, events_);
  }
  t.correction += seconds_since(t0);
  return true;
}

void Stepper::build_neighbors(bool reorder) {
  const double radius = (world_.radii.largest() + settings_.neighbors.skin) * world_.spacing;
  if (reorder) {
    neighbors_.bin(world_.particles.position, world_.domain, radius);
    world_.particles.permute(neighbors_.cell_order());
    neighbors_.follow_cell_order();
  }
  // Fixed walls and their dummies never move: the search keeps the pairs among them.
  const auto& p = world_.particles;
  fixed_.resize(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    fixed_[i] = world_.materials[p.material[i]].behaviour == Behaviour::FixedWall;
  }
  neighbors_.build(p.position, world_.domain, radius, fixed_);
  built_at_ = world_.particles.position;
  built_layout_ = world_.particles.layout();
  ++neighbor_builds_;
}

bool Stepper::lists_still_valid() const {
  return world_.particles.layout() == built_layout_ &&
         displacement_since(built_at_) < 0.5 * settings_.neighbors.skin * world_.spacing;
}

double Stepper::displacement_since(const std::vector<Vec3>& before) const {
  const auto& x = world_.particles.position;
  const auto n = static_cast<Index>(x.size());
  double max_d2 = 0.0;
  bool finite = true;
#pragma omp parallel for reduction(max : max_d2) reduction(&& : finite)
  for (Index i = 0; i < n; ++i) {
    const double d2 = world_.domain.displacement(before[i], x[i]).squaredNorm();
    finite = finite && std::isfinite(d2);
    max_d2 = std::max(max_d2, d2);
  }
  return finite ? std::sqrt(max_d2) : std::numeric_limits<double>::infinity();
}

bool Stepper::advance_solids(double dt, StepReport& report) {
  report.solid_substeps = 0;
  if (!has_solids_) return true;
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  if (implicit_solid_) {
    // One backward-Euler step of the solids; walls and tools then move over the whole step.
    const ImplicitSolid::Report r = implicit_solid_->advance(world_, neighbors_, dt);
    report.solid_substeps = 1;
    report.solid_iterations = r.iterations;
    report.solid_residual = r.residual;
    if (!r.converged) {
      report.failure = r.failure;
      return false;
    }
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (!moves_freely(p.kind[i]) && p.kind[i] != ParticleKind::Solid) {
        p.position[i] += p.velocity[i] * dt;
      }
    }
    return true;
  }
  // Elastic waves need a far smaller step than the fluid: the solids (and, so that they meet
  // them where they are, the walls and tools) advance in sub-steps of the largest size every
  // effect allows, with symplectic Euler; the fluid waits for the pressure step.
  // After a rollback the sub-step shrinks with the step (dt_scale_): an unstable solid recovers.
  double h = dt;
  for (const auto& e : pipeline_) h = std::min(h, dt_scale_ * e->solid_time_step_limit(world_).dt);
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt / h - 1e-9)));
  h = dt / substeps;
  for (int s = 0; s < substeps; ++s) {
    const SolidContext ctx{world_, neighbors_, h, dt, s, substeps};
    solid_acc_.assign(n, Vec3::Zero());
    for (auto& e : pipeline_) e->add_solid_acceleration(ctx, solid_acc_);
#pragma omp parallel for schedule(static)
    for (Index i = 0; i < n; ++i) {
      if (moves_freely(p.kind[i])) continue;
      if (p.kind[i] == ParticleKind::Solid) p.velocity[i] += solid_acc_[i] * h;
      p.position[i] += p.velocity[i] * h;
    }
  }
  report.solid_substeps = substeps;
  return true;
}

// The correction kicked the solid particles like the fluid (u += du, x += du dt); an implicit
// solid's damping must not count that displacement as the solid's own motion.
void Stepper::record_pressure_kick(double dt) {
  auto& p = world_.particles;
  const std::vector<Vec3>& du = projection_.velocity_change();
  std::vector<Vec3>& kick = p.vector_field(ImplicitSolid::kPressureKick);
  const auto n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (p.kind[i] == ParticleKind::Solid) kick[i] = du[i] * dt;
  }
}

void Stepper::move_explicitly(double dt, const std::vector<Vec3>& acc, bool move_walls) {
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (moves_freely(p.kind[i])) {
      p.velocity[i] += acc[i] * dt;
      p.position[i] += p.velocity[i] * dt;
    } else if (move_walls) {
      p.position[i] += p.velocity[i] * dt;  // walls slide, tools follow their poses
    }
  }
}

bool Stepper::state_is_sane(double dt, StepReport& report) const {
  const auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  double umax = 0.0;
  bool finite = true;
#pragma omp parallel for reduction(max : umax) reduction(&& : finite)
  for (Index i = 0; i < n; ++i) {
    const bool ok =
        p.position[i].allFinite() && p.velocity[i].allFinite() && std::isfinite(p.pressure[i]);
    finite = finite && ok;
    if (ok && has_dynamics(p.kind[i])) umax = std::max(umax, p.velocity[i].norm());
  }
  report.max_speed = umax;
  if (!finite) {
    report.failure = "NaN or Inf in the state";
    return false;
  }
  if (umax > settings_.stability.max_speed) {
    report.failure = "speed " + std::to_string(umax) + " m/s > max_speed " +
                     std::to_string(settings_.stability.max_speed);
    return false;
  }
  if (umax * dt / world_.spacing > settings_.stability.max_courant) {
    report.failure = "Courant number " + std::to_string(umax * dt / world_.spacing) +
                     " > max_courant " + std::to_string(settings_.stability.max_courant);
    return false;
  }
  return true;
}

}  // namespace mps
