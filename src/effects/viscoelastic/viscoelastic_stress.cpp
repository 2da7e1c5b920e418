#include "mps_sim/effects/viscoelastic/viscoelastic_stress.hpp"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <iterator>

#include "mps_sim/effects/viscoelastic/log_conformation.hpp"
#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/mps/no_slip_mirror.hpp"
#include "mps_sim/mps/renormalisation.hpp"

namespace mps {

namespace {
constexpr int kRow[6] = {0, 1, 2, 0, 0, 1};
constexpr int kCol[6] = {0, 1, 2, 1, 2, 2};
// A neighbourhood whose number density is below this share of n0 has a free surface in it.
constexpr double kFullNeighbourhood = 0.9;
}  // namespace

std::unique_ptr<ConstitutiveModel> ViscoelasticStress::make_model(const Settings& s) {
  const double lambda = s.relaxation_time, mu0 = s.polymer_viscosity;
  switch (s.model) {
    case Model::Giesekus:
      return std::make_unique<GiesekusModel>(lambda, s.alpha, mu0);
    case Model::Larson:
      return std::make_unique<LarsonModel>(lambda, s.zeta, s.modulus, mu0);
    case Model::PhanThienTanner:
      return std::make_unique<PhanThienTannerModel>(lambda, s.epsilon, mu0);
    case Model::UpperConvectedMaxwell:
      break;
  }
  return std::make_unique<UpperConvectedMaxwell>(lambda, mu0);
}

ViscoelasticStress::ViscoelasticStress(World& world, const Settings& settings)
    : ViscoelasticStress(world, make_model(settings), settings.materials, settings.formulation,
                         settings.surface_traction, settings.artificial_stress) {
  wall_surface_pressure_ = settings.wall_surface_pressure;
  renormalised_gradient_ = settings.velocity_gradient == Operator::Renormalised;
  renormalised_divergence_ = settings.stress_divergence == Operator::Renormalised;
}

ViscoelasticStress::ViscoelasticStress(World& world, std::unique_ptr<ConstitutiveModel> model,
                                       std::vector<char> carries_stress, Formulation formulation,
                                       SurfaceTraction surface_traction, double artificial_stress)
    : model_(std::move(model)),
      formulation_(formulation),
      surface_traction_(surface_traction),
      artificial_stress_(artificial_stress),
      carries_(std::move(carries_stress)) {
  for (const char* f : kFields) world.particles.add_scalar_field(f, 0.0);
  if (formulation_ == Formulation::LogConformation) {
    for (const char* f : kLogFields) world.particles.add_scalar_field(f, 0.0);  // c = I
  }
  if (surface_traction_ == SurfaceTraction::Pressure) {
    auto& p = world.particles;
    p.add_scalar_field(kPolymerSurfacePressure, 0.0);
    if (!p.has_field(kCapillaryPressure)) p.add_scalar_field(kCapillaryPressure, 0.0);
  }
}

ViscoelasticStress::Fields ViscoelasticStress::fields(Particles& p, const char* const (&names)[6]) {
  Fields f;
  for (int c = 0; c < 6; ++c) f[c] = &p.scalar_field(names[c]);
  return f;
}

Mat3 ViscoelasticStress::tensor(const Fields& f, std::size_t i) {
  Mat3 t;
  for (int c = 0; c < 6; ++c) {
    const double v = (*f[c])[i];
    t(kRow[c], kCol[c]) = v;
    t(kCol[c], kRow[c]) = v;
  }
  return t;
}

void ViscoelasticStress::store(const Fields& f, std::size_t i, const Mat3& tau) {
  for (int c = 0; c < 6; ++c) (*f[c])[i] = tau(kRow[c], kCol[c]);
}

void ViscoelasticStress::add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) {
  World& w = ctx.world;
  auto& p = w.particles;
  const auto n = static_cast<Index>(p.size());
  const double re = w.re_gradient();
  const double coef = ctx.ops.gradient_coefficient();
  const bool log = formulation_ == Formulation::LogConformation;
  const Fields f = fields(p);
  const Fields f_psi = log ? fields(p, kLogFields) : Fields{};
  load_state(p, f, f_psi);
  const bool artificial = artificial_stress_ > 0.0;
  const double w_l0 = weight(w.spacing, re);  // f_ij = w(r_ij) / w(l0) of the artificial stress
  const bool symmetric = surface_traction_ == SurfaceTraction::Symmetric;
  const bool pressure = surface_traction_ == SurfaceTraction::Pressure;
  std::vector<double>* surface_pressure =
      pressure ? &p.scalar_field(kPolymerSurfacePressure) : nullptr;
  const std::vector<double>* depth =
      p.has_field(kWallDistance) ? &p.scalar_field(kWallDistance) : nullptr;

#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    if (!carries(p, i)) {
      if (pressure) (*surface_pressure)[i] = 0.0;
      continue;
    }
    // Walls and tools in the velocity gradient: the no-slip mirror (no_slip_mirror.hpp), as in
    // the solvent's Laplacian. With a wall particle's own velocity the no-slip condition would sit
    // half a layer behind the wall surface, and the first fluid layer of a shear flow would see
    // about 3/4 of its shear rate (the plain gradient) and carry 3/4 of its polymer stress.
    const double di = depth ? distance_to_wall(w, ctx.ops.neighbors(), i, *depth) : 0.0;
    Mat3 grad_u = Mat3::Zero();  // L_ab = d u_a / d x_b (Eq. 38), as the neighbour sum S_i
    Mat3 m = Mat3::Zero();       // sum_j w_ij r_ij r_ij^T / r_ij^2 over every neighbour
    // tau's neighbour sums along each axis c, dtau[c]_ab = sum_j (tau_j - tau_i)_ab e_ij,c, over
    // the stress carriers; Eq. 32's plain MPS divergence is d/n0 sum_b dtau[b]_ab.
    std::array<Mat3, 3> dtau = {Mat3::Zero(), Mat3::Zero(), Mat3::Zero()};
    Mat3 m_carriers = Mat3::Zero();  // the same as m over the stress carriers
    Vec3 artificial_force = Vec3::Zero();
    Vec3 occupied = Vec3::Zero();  // sum_j e_ij over every particle: -n delta at a free surface
    double bound = 0.0;            // sum_j |e_ij| >= |occupied|
    for (const Index* jp = ctx.ops.neighbors().begin(i); jp != ctx.ops.neighbors().end(i); ++jp) {
      const Index j = *jp;
      const Vec3 r = w.domain.displacement(p.position[i], p.position[j]);
      const double r2 = r.squaredNorm();
      const double wij = weight(std::sqrt(r2), re);
      if (wij <= 0.0) continue;
      const Vec3 e = (wij / r2) * r;
      occupied += e;
      bound += wij / std::sqrt(r2);
      const Vec3 uj = moves_freely(p.kind[j]) || !depth
                          ? p.velocity[j]
                          : mirrored_velocity(p.velocity[i], p.velocity[j], (*depth)[j], di,
                                              1.5 * w.radii.gradient);
      grad_u += (uj - p.velocity[i]) * e.transpose();
      add_to_renormalisation(m, r, r2, wij);
      if (!carries(p, j)) continue;
      const Mat3 jump = tau_[j] - tau_[i];
      for (int c = 0; c < 3; ++c) dtau[c] += jump * e(c);
      add_to_renormalisation(m_carriers, r, r2, wij);
      if (artificial) {
        const double f2 = (wij / w_l0) * (wij / w_l0);
        artificial_force += (f2 * f2) * (tensile_[i] + tensile_[j]) * e;
      }
    }
    // On a free surface the neighbourhood, walls and tools included, is about half empty: its
    // number density sum_j w_ij = tr(m) is 0.68 n0 on a flat lattice surface, 0.99 n0 a layer
    // below, and within 2 % of n0 on a sheared lattice.
    const bool on_free_surface = m.trace() < kFullNeighbourhood * w.reference.n0_gradient;
    const Vec3 div =
        coef * artificial_force + stress_divergence(dtau, m, m_carriers, coef, w.dimension(),
                                                    renormalised_divergence_ && !on_free_surface);
    // surface_traction: symmetric, the symmetric form: d/n0 sum_j (tau_i + tau_j) e_ij is the
    // difference form plus d/n0 2 tau_i sum_j e_ij, the jump to the empty side's zero stress.
    const Vec3 jump_to_empty = symmetric ? Vec3(2.0 * coef * tau_[i] * occupied) : Vec3::Zero();
    if (pressure) (*surface_pressure)[i] = normal_stress(i, occupied, bound, w.dimension());
    Mat3 inverse;
    if (renormalised_gradient_ && invert_renormalisation(m, w.dimension(), inverse)) {
      grad_u = grad_u * inverse;
    } else {
      grad_u *= coef;
    }
    if (w.dimension() == 2) grad_u.row(2).setZero(), grad_u.col(2).setZero();
    acc[i] += (div + jump_to_empty) / w.materials[p.material[i]].density;
    advance(i, grad_u, ctx.dt);
  }
  if (pressure && wall_surface_pressure_) wall_surface_pressure(ctx, *surface_pressure);
  double largest = 0.0;
#pragma omp parallel for schedule(static) reduction(max : largest)
  for (Index i = 0; i < n; ++i) {
    if (!carries(p, i)) continue;
    if (log) store(f_psi, i, next_[i]);
    const Mat3 tau = log ? stress_from_log_conformation(*model_, next_[i]) : next_[i];
    store(f, i, tau);
    largest = std::max(largest, tau.norm());
  }
  largest_stress_ = largest;
}

// The polymer stress has no boundary condition at a wall: it is what the flow beside the wall
// makes it. So walls, tools and the particles of other materials carry the carriers' stress
// extended linearly, tau_j = tau_i + (grad tau)_i . r_ij, with (grad tau)_i = dtau M_carriers^-1
// the renormalised gradient over the stress carriers (exact for a linear stress, however
// one-sided the neighbourhood). Counted as tau_j = tau_i instead (no jump: a zero normal
// gradient), a wall would leave a particle beside it only the fluid side's share of the stress
// gradient, about half in the first layer: the first layers would pass on too little of the wall
// shear stress, and a channel's flux would be too large by O(l0 / h), as if the polymer were
// less viscous than it is. (With this and the velocity gradient's wall error, the 20-row
// Oldroyd-B channel of validation_viscoelastic_channel, the polymer 90 % of the viscosity,
// flows 18 % too fast on its lattice; with the scene's particle shifting, 19-31 %.)
//  - renormalised (stress_divergence: renormalised, away from free surfaces): div tau_a =
//    sum_b (grad tau)_ab,b = sum_b sum_c dtau[c]_ab (M_carriers^-1)_cb. The wall particles'
//    extension is then implied: their pairs would add nothing the gradient does not already say.
//  - plain (stress_divergence: mps, and on a free surface, where the number density of every
//    neighbour, walls included, is below 0.9 n0): the d/n0 sum over the carriers (exact on a full
//    lattice only: on a sheared one, the rows of a channel flow sliding past each other, it is a
//    few % short) plus the walls' pairs, sum_j (grad tau)_i r_ij e_ij = dtau M_carriers^-1 M_walls,
//    M_walls over every neighbour that carries no stress. The empty space beyond a free surface
//    counts as tau_i, the zero normal gradient that the surface_traction options build on (the
//    header). The renormalised form there would extend the stress into the empty space from a
//    one-sided neighbourhood: on the spinnability thread, with the renormalised velocity gradient,
//    it throws a surface particle out of the scene before the break.
// Where M_carriers is ill-posed (a thread one or two particles across) the plain sum over the
// carriers stands alone.
Vec3 ViscoelasticStress::stress_divergence(const std::array<Mat3, 3>& dtau, const Mat3& m_all,
                                           const Mat3& m_carriers, double coef, int dimension,
                                           bool renormalised) {
  Mat3 inverse;
  Mat3 k = coef * Mat3::Identity();  // div tau_a = sum_b sum_c dtau[c]_ab k_cb
  if (invert_renormalisation(m_carriers, dimension, inverse)) {
    k = renormalised ? inverse : Mat3(coef * (Mat3::Identity() + inverse * (m_all - m_carriers)));
  }
  Vec3 div = Vec3::Zero();
  for (int b = 0; b < 3; ++b) {
    for (int c = 0; c < 3; ++c) div += k(c, b) * dtau[c].col(b);
  }
  return div;
}

// In the log-conformation formulation tau_i comes from psi_i, never from the tau fields: those are
// an output, and a particle shift's Taylor step (particle_shifting.hpp) extrapolates each field on
// its own, which keeps psi a valid logarithm but can make tau indefinite (measured on
// config/scenes/viscoelastic_channel_2d.yaml at lambda = 3 s: with tau read back, the log run blew
// up too).
void ViscoelasticStress::load_state(const Particles& p, const Fields& tau, const Fields& psi) {
  const auto n = static_cast<Index>(p.size());
  const bool log = formulation_ == Formulation::LogConformation;
  tau_.resize(n);
  next_.resize(n);
  if (log) psi_.resize(n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (!carries(p, i)) {
      tau_[i] = Mat3::Zero();
      if (log) psi_[i] = Mat3::Zero();
    } else if (log) {
      psi_[i] = tensor(psi, i);
      tau_[i] = stress_from_log_conformation(*model_, psi_[i]);
    } else {
      tau_[i] = tensor(tau, i);
    }
  }
  if (artificial_stress_ <= 0.0) return;
  tensile_.resize(n);
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    tensile_[i] = Mat3::Zero();
    if (!carries(p, i)) continue;
    const Eigen::SelfAdjointEigenSolver<Mat3> eig(tau_[i]);
    for (int k = 0; k < 3; ++k) {
      const double s = eig.eigenvalues()(k);
      if (s > 0.0) {
        tensile_[i] -= artificial_stress_ * s * eig.eigenvectors().col(k) *
                       eig.eigenvectors().col(k).transpose();
      }
    }
  }
}

// The normal part of (-p I + tau).n = 0 on a free surface: p = n.tau.n with the outward normal
// n = s / |s| (s points away from the neighbours); tr(tau) / d where n is undefined.
double ViscoelasticStress::normal_stress(Index i, const Vec3& s, double bound, int d) const {
  constexpr double kDefinedShare = 0.1;  // of the bound sum_j |e_ij|
  const double length = s.norm();
  if (!(length > kDefinedShare * bound)) return tau_[i].topLeftCorner(d, d).trace() / d;
  const Vec3 n = s / length;
  return n.dot(tau_[i] * n);
}

// A wall or tool particle outside the pressure equation (on the free surface, where the fluid's
// surface meets the wall) has a prescribed pressure too: without this, 0, while the fluid's
// surface particle beside it holds n.tau.n. The capillary pressure's plain difference
// (p_j - p_i) e_ij then pulls that fluid particle toward the wall particle with a force that
// grows like 1 / r as they approach: measured on the spinnability scene (surface_traction:
// pressure, Larson zeta = 0.01, 0.18 m/s), a surface particle crept from 0.4 l0 to 0.04 l0 of a
// grip's wall particle, the run blew up at 0.187 s. The wall particle takes the
// weight-averaged n.tau.n of its stress-carrying neighbours (0 without any), so the surface
// pressure is continuous along the wall: the wall neither pulls nor pushes the contact line.
void ViscoelasticStress::wall_surface_pressure(const EffectContext& ctx,
                                               std::vector<double>& surface_pressure) const {
  const World& w = ctx.world;
  const auto& p = w.particles;
  const auto n = static_cast<Index>(p.size());
  const double re = w.re_gradient();
  // Reads the fluid's entries, writes the walls': no particle is both.
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    if (p.kind[i] != ParticleKind::Wall && p.kind[i] != ParticleKind::Solid) continue;
    double sum = 0.0, weights = 0.0;
    for (const Index* jp = ctx.ops.neighbors().begin(i); jp != ctx.ops.neighbors().end(i); ++jp) {
      const Index j = *jp;
      if (!carries(p, j)) continue;
      const double wij = weight(w.domain.displacement(p.position[i], p.position[j]).norm(), re);
      if (wij <= 0.0) continue;
      sum += wij * surface_pressure[j];
      weights += wij;
    }
    surface_pressure[i] = weights > 0.0 ? sum / weights : 0.0;
  }
}

// RK4 sub-steps h with |L| h <= 0.5: one step of a fluid time step is accurate only while the
// strain per step is small, and two particles that nearly meet (the thinnest part of a breaking
// thread) give |L| dt of 10 and more, where the single step's psi came out NaN (measured on the
// spinnability scene, surface_traction: pressure: |L| = 6.3e4 1/s, dt = 2.6e-4 s).
void ViscoelasticStress::advance(Index i, const Mat3& grad_u, double dt) {
  constexpr double kStrainPerSubstep = 0.5;
  const int substeps = static_cast<int>(
      std::min(1024.0, std::max(1.0, std::ceil(grad_u.norm() * dt / kStrainPerSubstep))));
  const double h = dt / substeps;
  const bool log = formulation_ == Formulation::LogConformation;
  Mat3 state = log ? psi_[i] : tau_[i];
  for (int s = 0; s < substeps; ++s) {
    state = log ? rk4_log_step(*model_, state, grad_u, h) : rk4_step(*model_, state, grad_u, h);
  }
  // No guard against a non-finite result: a NaN stress makes a NaN acceleration, which the
  // Stepper's checks catch and report (a guard that kept the old state was tried and dropped:
  // it hid the blow-up of a breaking thread).
  next_[i] = state;
}

std::vector<std::string> ViscoelasticStress::carried_fields() const {
  const auto& names = formulation_ == Formulation::LogConformation ? kLogFields : kFields;
  return {std::begin(names), std::end(names)};
}

std::vector<std::string> ViscoelasticStress::surface_pressure_fields() const {
  if (surface_traction_ != SurfaceTraction::Pressure) return {};
  return {kPolymerSurfacePressure};
}

TimeStepLimit ViscoelasticStress::time_step_limit(const World& world) const {
  // Explicit stress waves: c^2 = (G + |tau|) / rho with G = mu0 / lambda, the largest stress
  // over the particles (a stretched polymer stiffens: the wave speed grows with the tension).
  TimeStepLimit limit;
  limit.reason = "viscoelastic";
  const double lambda = model_->relaxation_time();
  limit.dt = 0.5 * lambda;
  for (std::size_t k = 0; k < world.materials.size(); ++k) {
    if (!carries_[k]) continue;
    const double wave =
        std::sqrt((model_->modulus() + largest_stress_) / world.materials[k].density);
    limit.dt = std::min(limit.dt, 0.5 * world.spacing / wave);
  }
  return limit;
}

}  // namespace mps
