#include "mps_sim/effects/elasticity/implicit_solid.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace mps {

namespace {

double dot(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  const auto n = static_cast<Index>(a.size());
  double sum = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : sum)
  for (Index k = 0; k < n; ++k) sum += a[k].dot(b[k]);
  return sum;
}

// y += a x
void add_scaled(double a, const std::vector<Vec3>& x, std::vector<Vec3>& y) {
  const auto n = static_cast<Index>(x.size());
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < n; ++k) y[k] += a * x[k];
}

}  // namespace

std::unique_ptr<ImplicitSolid> ImplicitSolid::create(World& world, const Pipeline& pipeline) {
  Elasticity* elasticity = nullptr;
  for (const auto& e : pipeline) {
    if (auto* el = dynamic_cast<Elasticity*>(e.get())) elasticity = el;
  }
  if (elasticity == nullptr ||
      elasticity->settings().integrator != Elasticity::Settings::Integrator::Implicit) {
    return nullptr;
  }
  std::vector<SolidPotential*> potentials;
  std::vector<Effect*> external;
  for (const auto& e : pipeline) {
    if (e.get() == elasticity) continue;
    if (auto* potential = dynamic_cast<SolidPotential*>(e.get())) {
      potentials.push_back(potential);
    } else {
      external.push_back(e.get());
    }
  }
  return std::make_unique<ImplicitSolid>(world, *elasticity, std::move(potentials),
                                         std::move(external));
}

ImplicitSolid::ImplicitSolid(World& world, Elasticity& elasticity,
                             std::vector<SolidPotential*> potentials, std::vector<Effect*> external)
    : elasticity_(elasticity),
      potentials_(std::move(potentials)),
      external_(std::move(external)),
      settings_(elasticity.settings()) {
  // The reference bonds now: built in the first step, a rollback of that step would restore the
  // particles' bond ids to "none".
  elasticity_.build_reference(world);
  world.particles.add_vector_field(kPressureKick);
  double stiffest = 0.0;
  for (const auto& m : world.materials) {
    if (m.behaviour == Behaviour::ElasticSolid) stiffest = std::max(stiffest, m.youngs_modulus);
  }
  force_floor_ = 1e-12 * std::max(stiffest, 1e-30) * std::pow(world.spacing, world.dimension() - 1);
  max_move_ = kMaxMove * world.spacing;
  const auto history = static_cast<std::size_t>(settings_.history);
  s_.resize(history);
  y_.resize(history);
  rho_.assign(history, 0.0);
  alpha_.assign(history, 0.0);
}

TimeStepLimit ImplicitSolid::time_step_limit(const World& world) const {
  TimeStepLimit limit;
  for (const SolidPotential* p : potentials_) {
    const TimeStepLimit l = p->implicit_time_step_limit(world);
    if (l.dt < limit.dt) limit = l;
  }
  return limit;
}

ImplicitSolid::Report ImplicitSolid::advance(World& world, const NeighborSearch& neighbors,
                                             double h) {
  Report report;
  report.failure = begin(world, neighbors, h);
  if (!report.failure.empty()) {
    report.converged = false;
    return report;
  }
  auto& p = world.particles;
  const Index m = elasticity_.ids();
  constexpr int kRuptureRounds = 4;
  for (int round = 0;; ++round) {
    if (!minimise(world, report)) {
      report.converged = false;
      char why[160];
      std::snprintf(why, sizeof why,
                    "the implicit solid did not converge in %d iterations (residual %.3g, "
                    "tolerance %.3g)",
                    settings_.max_iterations, report.residual, settings_.tolerance);
      report.failure = why;
      return report;
    }
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < m; ++k) {
      if (!free_[k]) continue;
      const Index i = elasticity_.particle_of_id(k);
      p.position[i] = x_[k];
      p.velocity[i] = (x_[k] - x_start_[k]) / h;
    }
    // Rupture on the converged state; the solid is solved again without the broken bonds.
    if (elasticity_.break_overstretched_bonds(world) == 0) break;
    update_preconditioner(world, h);
    stored_ = 0;
    energy_ = objective(world, x_, g_);
    internal_force_ = last_internal_force_;
    if (round + 1 == kRuptureRounds) break;  // the next step checks again
  }
  report.residual = relative_residual(g_);
  elasticity_.write_output_fields(world);
  for (SolidPotential* potential : potentials_) potential->end_implicit_step(world, x_);
  return report;
}

std::string ImplicitSolid::begin(World& world, const NeighborSearch& neighbors, double h) {
  h_ = h;
  elasticity_.begin_step(world, neighbors);
  const Index m = elasticity_.ids();
  const auto& p = world.particles;
  if (static_cast<Index>(mass_.size()) != m) {  // the first step: bonds were just built
    mass_.resize(m);
    for (Index k = 0; k < m; ++k) mass_[k] = elasticity_.mass_of_id(world, k);
    for (auto* v : {&x_start_, &damping_start_, &x_hat_, &x_, &g_, &d_, &trial_x_, &trial_g_,
                    &velocity_, &scratch_}) {
      v->assign(m, Vec3::Zero());
    }
    for (std::size_t i = 0; i < s_.size(); ++i) {
      s_[i].assign(m, Vec3::Zero());
      y_[i].assign(m, Vec3::Zero());
    }
    free_.assign(m, 0);
  }
  for (Index k = 0; k < m; ++k) {
    free_[k] = elasticity_.moves(k) && elasticity_.particle_of_id(k) >= 0;
  }
  // The constant accelerations of the step: the other effects (at x_n).
  external_acc_.assign(p.size(), Vec3::Zero());
  const SolidContext ctx{world, neighbors, h, h, 0, 1};
  for (Effect* e : external_) e->add_solid_acceleration(ctx, external_acc_);
  const auto& kick = p.vector_field(kPressureKick);
  double load = 0.0;
#pragma omp parallel for schedule(static) reduction(max : load)
  for (Index k = 0; k < m; ++k) {
    const Index i = elasticity_.particle_of_id(k);
    if (i < 0) {
      x_start_[k] = damping_start_[k] = x_hat_[k] = x_[k] = Vec3::Zero();
      continue;
    }
    x_start_[k] = p.position[i];
    x_[k] = p.position[i] + h * p.velocity[i];  // an anchor's end of step, a solid's first guess
    if (!free_[k]) {
      damping_start_[k] = x_start_[k];
      x_hat_[k] = x_[k];
      continue;
    }
    damping_start_[k] = x_start_[k] - kick[i];
    x_hat_[k] = x_[k] + h * h * external_acc_[i];
    // The load: the external force and the pressure's (its kick over h^2).
    load = std::max(load, mass_[k] * (external_acc_[i] + kick[i] / (h * h)).norm());
  }
  load_force_ = load;
  const auto& ids = p.scalar_field(Elasticity::kBondId);
  for (SolidPotential* potential : potentials_) {
    std::string why = potential->begin_implicit_step(world, neighbors, h, ids);
    if (!why.empty()) return why;
  }
  update_preconditioner(world, h);
  update_potential_stiffness(world);
  if (!preconditioner_.factorized()) return "the implicit solid's preconditioner did not factorise";
  stored_ = 0;
  energy_ = objective(world, x_, g_);
  internal_force_ = last_internal_force_;
  return "";
}

double ImplicitSolid::objective(const World& world, const std::vector<Vec3>& x,
                                std::vector<Vec3>& gradient) {
  const Index m = elasticity_.ids();
  const double h = h_;
  double inertia = 0.0;
#pragma omp parallel for schedule(static) reduction(+ : inertia)
  for (Index k = 0; k < m; ++k) {
    velocity_[k] = (x[k] - damping_start_[k]) / h;
    if (free_[k]) inertia += 0.5 * mass_[k] / (h * h) * (x[k] - x_hat_[k]).squaredNorm();
  }
  const bool damped = elasticity_.settings().damping > 0.0;
  double energy =
      inertia + elasticity_.energy(world, x, damped ? &velocity_ : nullptr, h, gradient);
  double internal = 0.0;
#pragma omp parallel for schedule(static) reduction(max : internal)
  for (Index k = 0; k < m; ++k) {
    if (free_[k]) internal = std::max(internal, gradient[k].squaredNorm());
  }
  last_internal_force_ = std::sqrt(internal);
  for (const SolidPotential* potential : potentials_) {
    energy += potential->potential(world, x, gradient);
  }
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) {
    gradient[k] =
        free_[k] ? Vec3(gradient[k] + mass_[k] / (h * h) * (x[k] - x_hat_[k])) : Vec3::Zero();
  }
  return energy;
}

double ImplicitSolid::relative_residual(const std::vector<Vec3>& gradient) const {
  const auto m = static_cast<Index>(gradient.size());
  double largest = 0.0;
#pragma omp parallel for schedule(static) reduction(max : largest)
  for (Index k = 0; k < m; ++k) largest = std::max(largest, gradient[k].squaredNorm());
  return std::sqrt(largest) / std::max({internal_force_, load_force_, force_floor_});
}

bool ImplicitSolid::minimise(const World& world, Report& report) {
  constexpr double kArmijo = 1e-4;
  constexpr int kTrials = 20;
  const auto history = static_cast<int>(s_.size());
  const Index m = elasticity_.ids();
  report.residual = relative_residual(g_);
  int iterations = 0;
  while (report.residual > settings_.tolerance) {
    if (iterations == settings_.max_iterations || !std::isfinite(energy_)) return false;
    direction(g_, d_);
    double slope = dot(g_, d_);
    if (!(slope < 0.0)) {  // not a descent direction: start the history again
      stored_ = 0;
      direction(g_, d_);
      slope = dot(g_, d_);
      if (!(slope < 0.0)) return false;
    }
    // No particle moves more than kMaxMove l0 in one iteration: a minimisation step may
    // otherwise carry a loosely bonded particle over an energy barrier (St Venant-Kirchhoff is not
    // convex in compression) into another basin, far from where the dynamics would take it.
    double longest = 0.0;
#pragma omp parallel for schedule(static) reduction(max : longest)
    for (Index k = 0; k < m; ++k) longest = std::max(longest, d_[k].squaredNorm());
    longest = std::sqrt(longest);
    double step = longest > max_move_ ? max_move_ / longest : 1.0, trial_energy = 0.0;
    bool accepted = false;
    for (int trial = 0; trial < kTrials && !accepted; ++trial) {
#pragma omp parallel for schedule(static)
      for (Index k = 0; k < m; ++k) trial_x_[k] = x_[k] + step * d_[k];
      trial_energy = objective(world, trial_x_, trial_g_);
      accepted = std::isfinite(trial_energy) && trial_energy <= energy_ + kArmijo * step * slope;
      if (accepted) break;
      // Backtrack to the minimum of the quadratic through E(0), E'(0) and E(step), within
      // [step / 10, step / 2].
      const double fit =
          std::isfinite(trial_energy)
              ? -slope * step * step / (2.0 * (trial_energy - energy_ - slope * step))
              : 0.1 * step;
      step = std::clamp(fit, 0.1 * step, 0.5 * step);
    }
    if (!accepted) return false;
    // The new pair (s, y) of the history; skipped unless the curvature is positive.
    const int slot = (newest_ + 1) % history;
#pragma omp parallel for schedule(static)
    for (Index k = 0; k < m; ++k) {
      s_[slot][k] = trial_x_[k] - x_[k];
      y_[slot][k] = trial_g_[k] - g_[k];
    }
    const double sy = dot(s_[slot], y_[slot]);
    if (sy > 1e-12 * std::sqrt(dot(s_[slot], s_[slot]) * dot(y_[slot], y_[slot]))) {
      rho_[slot] = 1.0 / sy;
      newest_ = slot;
      stored_ = std::min(stored_ + 1, history);
    }
    std::swap(x_, trial_x_);
    std::swap(g_, trial_g_);
    energy_ = trial_energy;
    internal_force_ = last_internal_force_;
    ++iterations;
    ++report.iterations;
    report.residual = relative_residual(g_);
  }
  return true;
}

void ImplicitSolid::direction(const std::vector<Vec3>& g, std::vector<Vec3>& d) {
  const auto history = static_cast<int>(s_.size());
  std::vector<Vec3>& q = scratch_;
  q = g;
  for (int n = 0; n < stored_; ++n) {  // newest first
    const int i = (newest_ - n + history) % history;
    alpha_[i] = rho_[i] * dot(s_[i], q);
    add_scaled(-alpha_[i], y_[i], q);
  }
  const auto m = static_cast<Index>(d.size());
  preconditioner_.solve(q, d);
  for (int n = stored_ - 1; n >= 0; --n) {  // oldest first
    const int i = (newest_ - n + history) % history;
    const double beta = rho_[i] * dot(y_[i], d);
    add_scaled(alpha_[i] - beta, s_[i], d);
  }
#pragma omp parallel for schedule(static)
  for (Index k = 0; k < m; ++k) d[k] = free_[k] ? Vec3(-d[k]) : Vec3::Zero();
}

void ImplicitSolid::build_preconditioner_pattern() {
  const auto& start = elasticity_.bond_start();
  const auto& other = elasticity_.bond_other();
  std::vector<std::pair<Index, Index>> pairs;
  pair_bond_.clear();
  const Index m = elasticity_.ids();
  for (Index k = 0; k < m; ++k) {
    for (int b = start[k]; b < start[k + 1]; ++b) {
      if (other[b] <= k) continue;
      pairs.push_back({k, other[b]});
      pair_bond_.push_back(b);
    }
  }
  preconditioner_.analyse(m, free_, std::move(pairs));
}

void ImplicitSolid::preconditioner_numbers(const World& world, double h,
                                           std::vector<double>& diagonal,
                                           std::vector<double>& weight) const {
  const Index m = elasticity_.ids();
  diagonal.resize(m);
  for (Index k = 0; k < m; ++k) diagonal[k] = mass_[k] / (h * h);
  const auto& pairs = preconditioner_.pairs();
  const auto& intact = elasticity_.bond_intact();
  const double damping = elasticity_.settings().damping;
  weight.resize(pairs.size());
  for (std::size_t q = 0; q < pairs.size(); ++q) {
    const Index k = pairs[q].first;
    const int b = pair_bond_[q];
    const Material& mat = world.materials[elasticity_.material_of_id(k)];
    // Between the shear and the longitudinal modulus (their geometric mean).
    const double kappa =
        std::sqrt(mat.shear_modulus() * (mat.lame_lambda() + 2.0 * mat.shear_modulus()));
    weight[q] =
        intact[b] ? (kappa + mat.density * damping / h) * elasticity_.reference_bond_laplacian(k, b)
                  : 0.0;
  }
}

void ImplicitSolid::update_potential_stiffness(const World& world) {
  const Index m = elasticity_.ids();
  std::vector<double>& target = stiffness_scratch_;
  target.assign(m, 0.0);
  for (const SolidPotential* potential : potentials_) potential->add_stiffness(world, x_, target);
  // Rows whose stiffness changed by more than a quarter of their diagonal in H0.
  std::vector<Index>& rows = changed_rows_;
  std::vector<double>& delta = changed_stiffness_;
  rows.clear();
  delta.clear();
  for (Index k = 0; k < m; ++k) {
    const double change = target[k] - potential_stiffness_[k];
    if (!free_[k] || std::abs(change) <= 0.25 * (h0_diagonal_[k] + potential_stiffness_[k]))
      continue;
    rows.push_back(k);
    delta.push_back(change);
    potential_stiffness_[k] = target[k];
  }
  if (!rows.empty()) preconditioner_.add_to_diagonal(rows, delta);
}

void ImplicitSolid::update_preconditioner(const World& world, double h) {
  if (preconditioner_.rows() != elasticity_.ids()) {
    build_preconditioner_pattern();
    potential_stiffness_.assign(elasticity_.ids(), 0.0);
  }
  const std::size_t broken = elasticity_.broken_bonds();
  const bool new_h = !(factor_h_ > 0.0) || h > 1.5 * factor_h_ || h < factor_h_ / 1.5;
  std::vector<int> gone;
  if (!new_h && broken != factor_broken_) {
    const auto& intact = elasticity_.bond_intact();
    for (std::size_t q = 0; q < pair_bond_.size(); ++q) {
      if (weight_[q] > 0.0 && !intact[pair_bond_[q]]) gone.push_back(static_cast<int>(q));
    }
  }
  factor_broken_ = broken;
  if (new_h || static_cast<int>(gone.size()) > kDowndatesPerRefactor) {
    if (new_h) factor_h_ = h;
    preconditioner_numbers(world, factor_h_, diagonal_, weight_);
    h0_diagonal_ = diagonal_;
    const auto& pairs = preconditioner_.pairs();
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      h0_diagonal_[pairs[q].first] += weight_[q];
      h0_diagonal_[pairs[q].second] += weight_[q];
    }
    for (std::size_t k = 0; k < diagonal_.size(); ++k) diagonal_[k] += potential_stiffness_[k];
    preconditioner_.factorize(free_, diagonal_, weight_);
    return;
  }
  if (gone.empty()) return;
  preconditioner_.downdate(gone);
  for (const int q : gone) weight_[q] = 0.0;
}

}  // namespace mps
