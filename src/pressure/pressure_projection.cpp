#include "mps_sim/pressure/pressure_projection.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>

#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/mps/operators.hpp"

namespace mps {

namespace {
using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}
}  // namespace

PressureProjection::PressureProjection(World& world, const NeighborSearch& neighbors,
                                       PressureSettings settings,
                                       std::vector<std::string> surface_pressure_fields)
    : world_(world),
      neighbors_(neighbors),
      settings_(std::move(settings)),
      surface_pressure_fields_(std::move(surface_pressure_fields)),
      solver_(make_pressure_solver(settings_)),
      surface_(make_surface_detector(settings_, world_)),
      multiphase_(fluid_densities_differ(world_)),
      heaviest_fluid_(heaviest_fluid_density(world_)) {
  // Checks the number of fields once (the step builds the sum without allocating).
  (void)PrescribedSurfacePressure(world_.particles, surface_pressure_fields_);
}

void PressureProjection::solve(double dt, PressureReport& report) {
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  auto t0 = Clock::now();
  const double re = world_.re_number_density();
  distances_.compute(p.position, world_.domain, neighbors_);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    double n_i = 0.0;  // Eq. 18
    const double* r = distances_.begin(i);
    for (const Index* j = neighbors_.begin(i); j != neighbors_.end(i); ++j, ++r) {
      n_i += weight(*r, re);
    }
    p.number_density[i] = n_i;
  }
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
  const PrescribedSurfacePressure surface_pressure(p, surface_pressure_fields_);
  assemble_ppe(world_, neighbors_, distances_, settings_, dt, ppe_,
               multiphase_ ? &density_ : nullptr, &surface_pressure);
  report.assembly_seconds += seconds_since(t0);

  t0 = Clock::now();
  const SolveReport solved = solver_->solve(ppe_.A(), ppe_.b(), ppe_.p());
  report.solver_iterations += solved.iterations;
  report.solver_residual = solved.residual;
  report.solver_converged = solved.converged;
  const bool capillary = ppe_.has_capillary();
  const bool clamp = settings_.clamp_negative && !capillary;  // else on the sum, below
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const Index r = ppe_.row_of_particle[i];
    p.pressure[i] = r < 0 ? 0.0 : (clamp && ppe_.solution[r] < 0.0) ? 0.0 : ppe_.solution[r];
  }
  if (capillary) solve_capillary_pressure(report);
  report.solve_seconds += seconds_since(t0);
}

// The capillary pressure: the same operator, no source, the Laplace pressure on the surface (and
// the polymer's n.tau.n, viscoelasticity surface_traction: pressure). It
// is kept apart from the pressure of Fig. 2 because the two enter the pressure force
// differently (see correct); particles.pressure gets their sum. The
// clamp of negative pressures (no tension) holds the pressure of Fig. 2 at >= 0, except next to
// another fluid (an air bubble), where it balances the interface force and is negative on one
// side: there only the sum is held at >= 0. Clamped to 0 there too, the jump across a bubble was
// 44 % of Laplace's (measured; 98 % this way); with only the sum clamped everywhere, a drop's
// inside drifted to 32 %.
void PressureProjection::solve_capillary_pressure(PressureReport& report) {
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  const SolveReport solved = solver_->solve(ppe_.A(), ppe_.b_capillary(), ppe_.p_capillary());
  report.solver_iterations += solved.iterations;
  report.solver_converged = report.solver_converged && solved.converged;
  const PrescribedSurfacePressure surface(p, surface_pressure_fields_);
  auto& capillary = p.scalar_field(kCapillaryPressure);
  const bool clamp = settings_.clamp_negative;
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

bool PressureProjection::next_to_other_fluid(Index i) const {
  const auto& p = world_.particles;
  if (!moves_freely(p.kind[i])) return false;
  for (const Index* jp = neighbors_.begin(i); jp != neighbors_.end(i); ++jp) {
    if (moves_freely(p.kind[*jp]) && p.material[*jp] != p.material[i]) return true;
  }
  return false;
}

double PressureProjection::heaviest_fluid_density(const World& world) {
  double hi = 0.0;
  for (const auto& m : world.materials) {
    if (m.behaviour == Behaviour::Fluid) hi = std::max(hi, m.density);
  }
  return hi;
}

bool PressureProjection::fluid_densities_differ(const World& world) {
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
void PressureProjection::smooth_density() {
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
void PressureProjection::correct(double dt) {
  auto& p = world_.particles;
  const auto n = static_cast<Index>(p.size());
  const MpsOperators ops(world_, neighbors_);
  const auto not_dummy = [&](Index j) { return p.kind[j] != ParticleKind::Dummy; };
  const double re = world_.re_gradient();
  const bool capillary = p.has_field(kCapillaryPressure) && dynamic_pressure_.size() == p.size();
  const std::vector<double>& pressure = capillary ? dynamic_pressure_ : p.pressure;

  // min_j p_j is the reference of the fluid particles' gradient only (walls keep p_i).
  min_pressure_.resize(n);
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    double pmin = pressure[i];
    if (settings_.minimum_pressure_gradient && moves_freely(p.kind[i])) {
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
  std::vector<Vec3>& du = du_;
  du.resize(n);
  const bool pairwise = multiphase_ && settings_.multiphase_gradient ==
                                           PressureSettings::MultiphaseGradient::Pairwise;
  const std::vector<double>* pc = capillary ? &p.scalar_field(kCapillaryPressure) : nullptr;
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    const double rho = world_.materials[p.material[i]].density;
    if (pairwise && moves_freely(p.kind[i])) {
      du[i] = -dt * pairwise_pressure_gradient(i, pressure, pc);  // Eq. 27, (1/rho grad p)_i
    } else if (moves_freely(p.kind[i])) {
      const double rho_i = multiphase_ ? density_[i] : rho;
      Vec3 grad = ops.gradient(i, pressure, min_pressure_[i], not_dummy);
      if (capillary) grad += ops.gradient(i, *pc, (*pc)[i], not_dummy);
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
Vec3 PressureProjection::pairwise_pressure_gradient(Index i, const std::vector<double>& pressure,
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

}  // namespace mps
