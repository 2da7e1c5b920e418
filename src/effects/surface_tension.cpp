#include "mps_sim/effects/surface_tension.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

#include "mps_sim/effects/viscoelastic/viscoelastic_stress.hpp"
#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/mps/reference_density.hpp"

namespace mps {
namespace {

constexpr const char* kNormal = "surface_normal";
constexpr const char* kCurvature = "curvature";
// A normal is defined where |n| exceeds this share of its peak across a flat surface.
constexpr double kDefinedShare = 0.1;

}  // namespace

SurfaceTension::SurfaceTension(World& world, Settings settings)
    : settings_(std::move(settings)), l0_(world.spacing), re_(settings_.radius * world.spacing) {
  world.particles.add_vector_field(kNormal);
  world.particles.add_scalar_field(kCurvature);
  world.particles.add_scalar_field(kSurfacePressure);
  world.particles.add_scalar_field(kCapillaryPressure);
  // The mean density of the liquid and the lightest other fluid (the liquid's alone if none).
  double liquid = 0.0, other = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < world.materials.size(); ++k) {
    const auto& m = world.materials[k];
    if (m.behaviour != Behaviour::Fluid) continue;
    if (settings_.liquid[k])
      liquid = std::max(liquid, m.density);
    else
      other = std::min(other, m.density);
  }
  interface_density_ = std::isfinite(other) ? 0.5 * (liquid + other) : liquid;
  // Calibration on the scene's lattice: K0 over a full lattice, then |n| on each row below the
  // flat surface y = 0 of a half lattice (liquid at heights <= 0), and its integral s.
  const int d = world.dimension();
  const int reach = static_cast<int>(std::ceil(settings_.radius));
  const int zr = d == 3 ? reach : 0;
  k0_ = smooth_weight_lattice_sum(d, l0_, re_);
  std::vector<double> row_normal(reach + 1, 0.0);
  for (int k = 0; k <= reach; ++k) {  // particle i at height -k
    for (int x = -reach; x <= reach; ++x) {
      for (int y = -k - reach; y <= 0; ++y) {  // j at height y
        for (int z = -zr; z <= zr; ++z) {
          const double dy = double(-k - y);  // y_i - y_j
          const double r = l0_ * std::sqrt(double(x * x) + dy * dy + double(z * z));
          if (r > 0.0) row_normal[k] += kernel_slope(r) * l0_ * dy / r / k0_;
        }
      }
    }
  }
  peak_normal_ = 0.0;
  for (const double n : row_normal) peak_normal_ = std::max(peak_normal_, std::abs(n));
  surface_integral_ = 0.0;
  for (const double n : row_normal) {
    if (std::abs(n) > kDefinedShare * peak_normal_) surface_integral_ += std::abs(n) * l0_;
  }
}

double SurfaceTension::kernel(double r) const {
  return smooth_weight(r, re_);
}
double SurfaceTension::kernel_slope(double r) const {
  return smooth_weight_slope(r, re_);
}

// A surface particle's centre lies l0/2 inside the surface it stands for (its volume l0^d reaches
// out to it), and kappa at the centre is that of a surface l0/2 smaller: for a sphere or circle of
// radius r the surface's curvature is (d - 1) / (r + l0/2), i.e. kappa / (1 + kappa l0 / (2(d-1))).
// Without this, a drop of radius 10 l0 came out 9.6 % above Laplace (measured).
double SurfaceTension::interface_curvature(double kappa, int d) const {
  const double shrink = 1.0 + kappa * 0.5 * l0_ / (d - 1);
  return shrink > 0.5 ? kappa / shrink : 2.0 * kappa;
}

double SurfaceTension::colour(const Particles& p, Index j) const {
  switch (p.kind[j]) {
    case ParticleKind::Fluid:
      return settings_.liquid[p.material[j]] ? 1.0 : 0.0;
    case ParticleKind::Wall:
    case ParticleKind::Dummy:
    case ParticleKind::Solid:
      return settings_.wall_colour;
  }
  return 0.0;
}

// On every fluid particle: n_i = grad cbar_i = sum_j c_j grad K_ij / K0, and the part of it that
// comes from the interface between the two phases, on which the force acts: on a liquid
// particle -sum_{j other phase} grad K_ij / K0 (the empty space beyond a free surface and walls
// counted as liquid), on a particle of the other phase sum_{j liquid} grad K_ij / K0.
void SurfaceTension::compute_normals(const EffectContext& ctx) {
  const World& w = ctx.world;
  const auto& p = w.particles;
  auto& normal = ctx.world.particles.vector_field(kNormal);
  const auto n = static_cast<Index>(p.size());
  interface_normal_.resize(n);
  const auto& nb = ctx.ops.neighbors();
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    Vec3 g = Vec3::Zero();
    Vec3 g_phase = Vec3::Zero();
    const bool liquid_i = is_liquid(p, i);
    if (p.kind[i] == ParticleKind::Fluid) {
      for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
        const Index j = *jp;
        const Vec3 r = w.domain.displacement(p.position[j], p.position[i]);  // x_i - x_j
        const double dist = r.norm();
        if (dist <= 0.0 || dist >= re_) continue;
        const Vec3 grad = kernel_slope(dist) / dist * r;  // grad_i K_ij
        g += colour(p, j) * grad;
        if (p.kind[j] != ParticleKind::Fluid) continue;
        if (liquid_i && !is_liquid(p, j)) g_phase -= grad;
        if (!liquid_i && is_liquid(p, j)) g_phase += grad;
      }
    }
    normal[i] = g / k0_;
    interface_normal_[i] = g_phase / k0_;
  }
}

// kappa_i = -div(m)_i with m = n / |n|, from the corrected gradient of m over the fluid
// neighbours j whose normal is defined: grad m = B^-1 sum_j grad K_ij (m_j - m_i)^T with
// B = sum_j grad K_ij (x_j - x_i)^T (Bonet & Lok 1999). The defined neighbours lie in a band a few
// particles thick along the surface; the scalar normalisation of Morris (2000) would count the
// band's tangential extent twice and overestimate kappa by up to 2x (measured: 1.6x on a drop of
// 10 l0), the matrix B does not.
void SurfaceTension::compute_curvature(const EffectContext& ctx) {
  const World& w = ctx.world;
  const auto& p = w.particles;
  const auto& normal = p.vector_field(kNormal);
  auto& curvature = ctx.world.particles.scalar_field(kCurvature);
  const auto n = static_cast<Index>(p.size());
  const auto& nb = ctx.ops.neighbors();
  const double defined = kDefinedShare * peak_normal_;
  const bool planar = w.dimension() == 2;
#pragma omp parallel for schedule(dynamic, 256)
  for (Index i = 0; i < n; ++i) {
    curvature[i] = 0.0;
    const double ni = normal[i].norm();
    if (p.kind[i] != ParticleKind::Fluid || ni <= defined) continue;
    const Vec3 mi = normal[i] / ni;
    Eigen::Matrix3d b = Eigen::Matrix3d::Zero();
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
      const Index j = *jp;
      if (p.kind[j] != ParticleKind::Fluid) continue;
      const double nj = normal[j].norm();
      if (nj <= defined) continue;
      const Vec3 r = w.domain.displacement(p.position[j], p.position[i]);  // x_i - x_j
      const double dist = r.norm();
      if (dist <= 0.0 || dist >= re_) continue;
      const Vec3 grad = kernel_slope(dist) / dist * r;  // grad_i K_ij
      b -= grad * r.transpose();
      s += grad * (normal[j] / nj - mi).transpose();
    }
    if (planar) b(2, 2) = 1.0;
    const Eigen::FullPivLU<Eigen::Matrix3d> lu(b);
    if (!lu.isInvertible()) continue;
    // Only the tangential part of grad m is curvature: m.(grad m) m = grad |m|^2 / 2 = 0 for a
    // unit field, so the normal part is discretisation noise.
    const Eigen::Matrix3d g = lu.solve(s);  // g(a, b) = d m_b / d x_a
    curvature[i] = -(g.trace() - mi.dot(g * mi));
  }
}

void SurfaceTension::add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) {
  compute_normals(ctx);
  compute_curvature(ctx);
  auto& p = ctx.world.particles;
  const auto& curvature = p.scalar_field(kCurvature);
  auto& surface_pressure = p.scalar_field(kSurfacePressure);
  const auto& capillary = p.scalar_field(kCapillaryPressure);
  const std::vector<double>* polymer_surface =
      p.has_field(ViscoelasticStress::kPolymerSurfacePressure)
          ? &p.scalar_field(ViscoelasticStress::kPolymerSurfacePressure)
          : nullptr;
  const auto n = static_cast<Index>(p.size());
  const double gamma = settings_.coefficient;
  const int d = ctx.world.dimension();
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    // Free surface: Laplace, p = gamma kappa, held by the pressure equation (Eq. 29 integrated
    // across the surface). A liquid particle the detector may mark as surface while the colour
    // sees no surface around it (an interior particle in a sparse moment) keeps its pressure.
    const bool liquid = is_liquid(p, i);
    if (curvature[i] == 0.0) {
      // capillary[i] holds the polymer's surface pressure too (if any): only Laplace's part here.
      const double polymer = polymer_surface != nullptr ? (*polymer_surface)[i] : 0.0;
      surface_pressure[i] = p.kind[i] == ParticleKind::Fluid ? capillary[i] - polymer : 0.0;
      continue;
    }
    surface_pressure[i] = liquid ? gamma * interface_curvature(curvature[i], d) : 0.0;
    // Interface with the other phase: Eq. 29 as a force per volume gamma kappa delta n, with
    // delta = |n| / 2s over both sides, given to each side in proportion to its density
    // (Brackbill's density scaling: both sides accelerate alike, the light phase is not flung).
    acc[i] += gamma / (2.0 * surface_integral_ * interface_density_) * curvature[i] *
              interface_normal_[i];
  }
}

TimeStepLimit SurfaceTension::time_step_limit(const World& world) const {
  // Brackbill et al. (1992): dt <= sqrt(rho_avg l0^3 / (2 pi gamma)), rho_avg the mean of the
  // liquid's density and the lightest fluid's.
  double lightest = std::numeric_limits<double>::infinity();
  for (const auto& m : world.materials) {
    if (m.behaviour == Behaviour::Fluid) lightest = std::min(lightest, m.density);
  }
  TimeStepLimit limit;
  limit.reason = "capillary";
  for (std::size_t k = 0; k < world.materials.size(); ++k) {
    if (!settings_.liquid[k]) continue;
    const double rho = 0.5 * (world.materials[k].density + lightest);
    limit.dt = std::min(limit.dt, std::sqrt(rho * std::pow(world.spacing, 3) /
                                            (2.0 * M_PI * settings_.coefficient)));
  }
  return limit;
}

}  // namespace mps
