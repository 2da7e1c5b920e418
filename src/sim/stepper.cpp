#include "mps_sim/sim/stepper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "mps_sim/mps/kernel.hpp"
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

}  // namespace

Stepper::Stepper(World& world, Pipeline pipeline, StepperSettings settings)
    : world_(world),
      pipeline_(std::move(pipeline)),
      settings_(std::move(settings)),
      solver_(make_pressure_solver(settings_.pressure)),
      surface_(make_surface_detector(settings_.pressure, world_)),
      shifting_(with_carried_fields(settings_.shifting, pipeline_)),
      has_solids_(world_.count(ParticleKind::Solid) > 0),
      multiphase_(fluid_densities_differ(world_)),
      heaviest_fluid_(heaviest_fluid_density(world_)) {}

TimeStepLimit Stepper::next_time_step() const {
  const auto& ts = settings_.time_step;
  TimeStepLimit limit{ts.dt, ts.adaptive ? "max_dt" : "fixed"};
  if (ts.adaptive) {
    double umax = 0.0;
    const auto& p = world_.particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (has_dynamics(p.kind[i])) umax = std::max(umax, p.velocity[i].norm());
    }
    if (umax > 0.0 && ts.courant * world_.spacing / umax < limit.dt) {
      limit = {ts.courant * world_.spacing / umax, "courant"};
    }
    for (const auto& e : pipeline_) {
      const TimeStepLimit l = e->time_step_limit(world_);
      if (l.dt < limit.dt) limit = l;
    }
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
  report.solid_substeps = advance_solids(dt);
  t.solids += seconds_since(t0);
  t0 = Clock::now();
  move_explicitly(dt, acc_, report.solid_substeps == 0);
  if (settings_.collision.enabled) collide();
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

  solve_pressure(dt, report);
  if (!report.solver_converged) {
    // A failed factorisation (matrix not positive definite) or a CG that did not reach its
    // tolerance: the pressure cannot be trusted, so the step is rolled back with a smaller dt.
    report.failure = solver_->name() + " did not converge (residual " +
                     std::to_string(report.solver_residual) + ")";
    return false;
  }

  t0 = Clock::now();
  correct_with_pressure_gradient(dt);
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
  neighbors_.build(world_.particles.position, world_.domain, radius);
  if (reorder) {
    world_.particles.permute(neighbors_.cell_order());
    neighbors_.build(world_.particles.position, world_.domain, radius);
  }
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

int Stepper::advance_solids(double dt) {
  // Elastic waves need a far smaller step than the fluid: the solids (and, so that they meet
  // them where they are, the walls and tools) advance in sub-steps of the largest size every
  // effect allows, with symplectic Euler; the fluid waits for the pressure step.
  if (!has_solids_) return 0;
  // After a rollback the sub-step shrinks with the step (dt_scale_): an unstable solid recovers.
  double h = dt;
  for (const auto& e : pipeline_) h = std::min(h, dt_scale_ * e->solid_time_step_limit(world_).dt);
  const int substeps = std::max(1, static_cast<int>(std::ceil(dt / h - 1e-9)));
  h = dt / substeps;
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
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
  return substeps;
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

void Stepper::collide() {
  // Koshizuka's sample code: approaching pairs closer than the collision distance exchange
  // momentum with a restitution coefficient; walls have infinite mass.
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  const double dc_fluid = settings_.collision.distance * world_.spacing;
  const double dc_solid = settings_.collision.solid_distance * world_.spacing;
  const double dc_light = settings_.collision.light_distance > 0.0
                              ? settings_.collision.light_distance * world_.spacing
                              : dc_fluid;
  const double dc_max = std::max({dc_fluid, dc_solid, dc_light});
  const auto light = [&](Index k) {
    return p.kind[k] == ParticleKind::Fluid &&
           world_.materials[p.material[k]].density < heaviest_fluid_;
  };
  const double e = settings_.collision.restitution;
  std::vector<Vec3>& new_velocity = acc_;  // reuse the acceleration buffer
  new_velocity = p.velocity;
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    if (!moves_freely(p.kind[i])) continue;
    const double mi = world_.materials[p.material[i]].density;
    Vec3 u = p.velocity[i];
    for (const Index* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
      const Index j = *jp;
      const Vec3 r = world_.domain.displacement(p.position[i], p.position[j]);
      const double dist = r.norm();
      if (dist >= dc_max || dist <= 0.0) continue;
      const bool light_pair = light(i) && light(j);
      const double dc = p.kind[j] == ParticleKind::Solid ? dc_solid
                        : light_pair                     ? dc_light
                                                         : dc_fluid;
      if (dist >= dc) continue;
      const Vec3 nrm = r / dist;
      const double approach = (u - p.velocity[j]).dot(nrm);
      if (approach <= 0.0) continue;
      if (moves_freely(p.kind[j])) {
        const double mj = world_.materials[p.material[j]].density;
        u -= (1.0 + e) * mj / (mi + mj) * approach * nrm;
      } else {
        u -= (1.0 + e) * approach * nrm;
      }
    }
    new_velocity[i] = u;
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!moves_freely(p.kind[i])) continue;
    p.velocity[i] = new_velocity[i];
  }
  if (settings_.collision.wall_push_out) push_out_of_walls(dc_fluid);
}

// collision.wall_push_out: each fluid particle closer than dc to wall or tool particles moves
// out by the largest overlap, along the sum of the overlapping pairs' directions (a corner's two
// walls push it out diagonally); walls do not move.
void Stepper::push_out_of_walls(double dc) {
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  std::vector<Vec3>& shift = acc_;  // reuse the acceleration buffer
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    shift[i].setZero();
    if (!moves_freely(p.kind[i])) continue;
    Vec3 away = Vec3::Zero();
    double overlap = 0.0;
    for (const Index* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
      const Index j = *jp;
      if (p.kind[j] != ParticleKind::Wall) continue;
      const Vec3 r = world_.domain.displacement(p.position[j], p.position[i]);  // j to i
      const double dist = r.norm();
      if (dist >= dc || dist <= 0.0) continue;
      away += (dc - dist) / dist * r;
      overlap = std::max(overlap, dc - dist);
    }
    const double length = away.norm();
    if (length > 0.0) shift[i] = (overlap / length) * away;
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) p.position[i] += shift[i];
}

void Stepper::solve_pressure(double dt, StepReport& report) {
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  auto t0 = Clock::now();
  const double re = world_.re_number_density();
  const MpsOperators ops(world_, neighbors_);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) p.number_density[i] = ops.number_density(i, re);
  surface_->detect(world_, neighbors_);

  const double n0 = world_.reference.n0_number_density;
  double err = 0.0;
#pragma omp parallel for reduction(max : err)
  for (Index i = 0; i < n; ++i) {
    if (moves_freely(p.kind[i]) && !p.on_surface[i]) {
      err = std::max(err, std::abs(p.number_density[i] - n0) / n0);
    }
  }
  report.max_density_error = err;

  if (multiphase_) smooth_density();
  assemble_ppe(world_, neighbors_, settings_.pressure, dt, ppe_, multiphase_ ? &density_ : nullptr);
  report.phase.ppe_assembly += seconds_since(t0);

  t0 = Clock::now();
  const SolveReport solved = solver_->solve(ppe_.A(), ppe_.b(), ppe_.p());
  report.solver_iterations += solved.iterations;
  report.solver_residual = solved.residual;
  report.solver_converged = solved.converged;
  const bool capillary = ppe_.has_capillary();
  const bool clamp = settings_.pressure.clamp_negative && !capillary;  // else on the sum, below
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const Index r = ppe_.row_of_particle[i];
    p.pressure[i] = r < 0 ? 0.0 : (clamp && ppe_.solution[r] < 0.0) ? 0.0 : ppe_.solution[r];
  }
  if (capillary) solve_capillary_pressure(report);
  report.phase.ppe_solve += seconds_since(t0);
}

// The capillary pressure: the same operator, no source, the Laplace pressure on the surface (and
// the polymer's n.tau.n, viscoelasticity surface_traction: pressure). It
// is kept apart from the pressure of Fig. 2 because the two enter the pressure force
// differently (see correct_with_pressure_gradient); particles.pressure gets their sum. The
// clamp of negative pressures (no tension) holds the pressure of Fig. 2 at >= 0, except next to
// another fluid (an air bubble), where it balances the interface force and is negative on one
// side: there only the sum is held at >= 0. Clamped to 0 there too, the jump across a bubble was
// 44 % of Laplace's (measured; 98 % this way); with only the sum clamped everywhere, a drop's
// inside drifted to 32 %.
void Stepper::solve_capillary_pressure(StepReport& report) {
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  const SolveReport solved = solver_->solve(ppe_.A(), ppe_.b_capillary(), ppe_.p_capillary());
  report.solver_iterations += solved.iterations;
  report.solver_converged = report.solver_converged && solved.converged;
  const PrescribedSurfacePressure surface(p);
  auto& capillary = p.scalar_field(kCapillaryPressure);
  const bool clamp = settings_.pressure.clamp_negative;
  dynamic_pressure_.resize(n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const Index r = ppe_.row_of_particle[i];
    capillary[i] = r >= 0 ? ppe_.solution_capillary[r] : p.on_surface[i] ? surface(i) : 0.0;
    double dynamic = p.pressure[i];
    if (clamp) dynamic = std::max(dynamic, next_to_other_fluid(i) ? -capillary[i] : 0.0);
    dynamic_pressure_[i] = dynamic;
    p.pressure[i] = dynamic + capillary[i];
  }
}

bool Stepper::next_to_other_fluid(Index i) const {
  const auto& p = world_.particles;
  if (!moves_freely(p.kind[i])) return false;
  for (const Index* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
    if (moves_freely(p.kind[*jp]) && p.material[*jp] != p.material[i]) return true;
  }
  return false;
}

double Stepper::heaviest_fluid_density(const World& world) {
  double hi = 0.0;
  for (const auto& m : world.materials) {
    if (m.behaviour == Behaviour::Fluid) hi = std::max(hi, m.density);
  }
  return hi;
}

bool Stepper::fluid_densities_differ(const World& world) {
  double lo = std::numeric_limits<double>::infinity(), hi = 0.0;
  for (const auto& m : world.materials) {
    if (m.behaviour != Behaviour::Fluid) continue;
    lo = std::min(lo, m.density);
    hi = std::max(hi, m.density);
  }
  return hi > lo;
}

// Fluids of different density (water and air) meet at an interface the pressure equation and
// the pressure force cannot resolve as a jump: each fluid particle takes the density smoothed
// over its fluid neighbours, rho~_i = sum_j rho_j k_ij / sum_j k_ij with k = (1 - r/re)^2 over
// the number-density radius (self weight 1), and both the pressure equation and the pressure
// force use it (the smoothed-density multiphase MPS of Shakibaeinia & Jin 2012; Duan et al.
// 2019). With the materials' own densities a 2D bubble at a density ratio of 10 blew up within
// 1 ms (measured). Walls and tools keep their material's density.
void Stepper::smooth_density() {
  const auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  const double re = world_.re_number_density();
  density_.resize(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    const double rho_i = world_.materials[p.material[i]].density;
    if (!moves_freely(p.kind[i])) {
      density_[i] = rho_i;
      continue;
    }
    double sum = rho_i, weight_sum = 1.0;
    for (const Index* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
      const Index j = *jp;
      if (!moves_freely(p.kind[j])) continue;
      const double r = world_.domain.displacement(p.position[i], p.position[j]).norm();
      if (r >= re) continue;
      const double k = (1.0 - r / re) * (1.0 - r / re);
      sum += k * world_.materials[p.material[j]].density;
      weight_sum += k;
    }
    density_[i] = sum / weight_sum;
  }
}

// Eq. 27 with the pressure of Fig. 2 (the stabilised form with p_j - min_j p_j by default).
// A capillary pressure (surface tension) enters with the plain difference p_j - p_i: it is
// smooth, and a drop at rest has it uniform inside, which p_j - min p would turn into a push on
// the surface particles (measured: a drop of 10 l0 fell apart within 0.1 s).
void Stepper::correct_with_pressure_gradient(double dt) {
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  const MpsOperators ops(world_, neighbors_);
  const auto not_dummy = [&](Index j) { return p.kind[j] != ParticleKind::Dummy; };
  const double re = world_.re_gradient();
  const bool capillary = p.has_field(kCapillaryPressure) && dynamic_pressure_.size() == p.size();
  const std::vector<double>& pressure = capillary ? dynamic_pressure_ : p.pressure;

  min_pressure_.resize(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    double pmin = pressure[i];
    if (settings_.pressure.minimum_pressure_gradient) {
      for (const Index* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
        const Index j = *jp;
        if (!not_dummy(j)) continue;
        if (world_.domain.displacement(p.position[i], p.position[j]).squaredNorm() < re * re) {
          pmin = std::min(pmin, pressure[j]);
        }
      }
    }
    min_pressure_[i] = pmin;
  }
  std::vector<Vec3>& du = acc_;
  const bool pairwise = multiphase_ && settings_.pressure.multiphase_gradient == "pairwise";
  const std::vector<double>* pc = capillary ? &p.scalar_field(kCapillaryPressure) : nullptr;
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    const double rho = world_.materials[p.material[i]].density;
    if (pairwise && moves_freely(p.kind[i])) {
      du[i] = -dt * pairwise_pressure_gradient(i, pressure, pc);  // Eq. 27, (1/rho grad p)_i
    } else if (moves_freely(p.kind[i])) {
      const double rho_i = multiphase_ ? density_[i] : rho;
      Vec3 grad = ops.gradient(i, pressure, min_pressure_[i], not_dummy);
      if (capillary) {
        const auto& pc = p.scalar_field(kCapillaryPressure);
        grad += ops.gradient(i, pc, pc[i], not_dummy);
      }
      du[i] = -dt / rho_i * grad;  // Eq. 27
    } else if (p.kind[i] == ParticleKind::Solid) {
      // The fluid's pressure on a solid particle: the symmetric pair force of the MPS gradient
      // over fluid neighbours only (inside the solid, its own stress acts instead). Its pressure
      // p_i is the PPE's wall value.
      Vec3 f = Vec3::Zero();
      for (const Index* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
        if (moves_freely(p.kind[*jp])) f += ops.pressure_pair_term(*jp, i);
      }
      du[i] = dt / rho * ops.gradient_coefficient() * f;
    } else {
      du[i].setZero();
    }
  }
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    p.velocity[i] += du[i];
    p.position[i] += du[i] * dt;
  }
}

// (1/rho grad p)_i with the pair density of the PPE (multiphase_gradient: pairwise):
//   d/n0 sum_j (p_j - p^_i) / rho_ij r_ij / |r_ij|^2 w(r_ij),  rho_ij = (rho~_i + rho~_j) / 2,
// the same rho_ij as in the Laplacian of Eq. 28, so that the pressure the PPE finds for a pair
// moves it as the PPE assumed (Khayyer & Gotoh 2013; Duan et al. 2019). p^_i is min_j p_j (the
// stabiliser) for the heaviest fluid and p_i for lighter ones: for an air particle the
// stabiliser's p_i - min p is water-scale (the hydrostatic difference across its neighbourhood)
// and over the air's density it threw air particles at 1,000 m/s within the first steps
// (measured on bubble_2d at 1000:1). The capillary pressure enters with p_j - p_i.
Vec3 Stepper::pairwise_pressure_gradient(Index i, const std::vector<double>& pressure,
                                         const std::vector<double>* capillary) const {
  const auto& p = world_.particles;
  const double re = world_.re_gradient();
  const double rho_i = density_[i];
  const bool light = world_.materials[p.material[i]].density < heaviest_fluid_;
  const double ref = light ? pressure[i] : min_pressure_[i];
  Vec3 g = Vec3::Zero();
  for (const Index* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
    const Index j = *jp;
    if (p.kind[j] == ParticleKind::Dummy) continue;
    const Vec3 r = world_.domain.displacement(p.position[i], p.position[j]);
    const double r2 = r.squaredNorm();
    const double w = weight(std::sqrt(r2), re);
    if (w <= 0.0) continue;
    double dp = pressure[j] - ref;
    if (capillary != nullptr) dp += (*capillary)[j] - (*capillary)[i];
    g += dp / (0.5 * (rho_i + density_[j]) * r2) * w * r;
  }
  return MpsOperators(world_, neighbors_).gradient_coefficient() * g;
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
