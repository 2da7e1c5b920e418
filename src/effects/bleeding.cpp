#include "mps_sim/effects/bleeding.hpp"

#include <Eigen/Dense>
#include <cmath>

#include "mps_sim/effects/elasticity.hpp"
#include "mps_sim/mps/kernel.hpp"
#include "mps_sim/mps/neighbor_search.hpp"

namespace mps {

const Bleeding* Bleeding::of(const Pipeline& pipeline) {
  return find_effect<Bleeding>(pipeline);
}

Bleeding::Bleeding(World& world, Settings settings)
    : settings_(settings), particle_volume_(std::pow(world.spacing, world.dimension())) {
  world.particles.add_scalar_field(kLeaked, 0.0);
  world.particles.add_scalar_field(kWinding, 1.0);
  world.particles.add_vector_field(kWallNormal);
  reference_normals(world);
}

// The lining and its reference normals N (see the header), on the initial configuration; then
// w0, the mean raw winding number of the blood, which calibrates w to 1 in the intact lumen.
void Bleeding::reference_normals(World& world) {
  auto& p = world.particles;
  const auto& X = p.vector_field(kInitialPosition);
  auto& normal = p.vector_field(kWallNormal);
  const auto n = static_cast<Index>(p.size());
  const double re = world.re_number_density();
  std::vector<char> encloses(world.materials.size(), 0);
  encloses[settings_.wall] = 1;
  for (const Index m : settings_.closed_by) encloses[m] = 1;
  NeighborSearch nb;
  nb.build(X, world.domain, re);
  for (Index i = 0; i < n; ++i) {
    normal[i] = Vec3::Zero();
    if (!encloses[p.material[i]] || p.kind[i] == ParticleKind::Dummy) continue;
    for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
      if (p.material[*jp] != settings_.blood) continue;
      const Vec3 x = world.domain.displacement(X[*jp], X[i]);  // X_i - X_b
      const double r = x.norm();
      if (r > 0.0) normal[i] += weight(r, re) * x / r;
    }
    if (normal[i].squaredNorm() > 0.0) normal[i].normalize();
  }
  std::vector<Vec3> lining;
  std::vector<Vec3> strength;
  for (Index i = 0; i < n; ++i) {
    if (normal[i].squaredNorm() > 0.0) lining.push_back(X[i]), strength.push_back(normal[i]);
  }
  double sum = 0.0;
  int count = 0;
  for (Index i = 0; i < n; ++i) {
    if (p.material[i] != settings_.blood || p.kind[i] != ParticleKind::Fluid) continue;
    sum += raw_winding(lining, strength, X[i], world.dimension());
    ++count;
  }
  w0_ = count > 0 ? sum / count : 1.0;
  if (!(w0_ > 0.0)) w0_ = 1.0;  // no lining around the blood: nothing is ever inside
}

double Bleeding::raw_winding(const std::vector<Vec3>& x, const std::vector<Vec3>& s, const Vec3& q,
                             int d) {
  // Flux of the point source at q through the lining's area elements s_j (outward):
  // sum_j s_j . (x_j - q) / (S_d |x_j - q|^d), S_2 = 2 pi, S_3 = 4 pi.
  const double pi = 3.14159265358979323846;
  double w = 0.0;
  for (std::size_t j = 0; j < x.size(); ++j) {
    const Vec3 r = x[j] - q;
    const double r2 = r.squaredNorm();
    if (r2 == 0.0) continue;
    w += s[j].dot(r) / (d == 2 ? r2 : r2 * std::sqrt(r2));
  }
  return w / (d == 2 ? 2.0 * pi : 4.0 * pi);
}

void Bleeding::lining_now(const EffectContext& ctx) {
  const World& w = ctx.world;
  const auto& p = w.particles;
  const auto& X = p.vector_field(kInitialPosition);
  const auto& N = p.vector_field(kWallNormal);
  const auto& nb = ctx.ops.neighbors();
  const auto n = static_cast<Index>(p.size());
  const double re = w.re_number_density();
  const bool flat = w.dimension() == 2;
  // Loose wall (more than half its bonds broken: the debris of a cut) is no longer wall.
  const std::vector<double>* damage =
      p.has_field(Elasticity::kDamage) ? &p.scalar_field(Elasticity::kDamage) : nullptr;
  area_.assign(n, Vec3::Zero());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    if (N[i].squaredNorm() == 0.0) continue;
    if (damage && (*damage)[i] > 0.5) continue;
    if (p.kind[i] != ParticleKind::Solid) {  // a fixed wall closing the lumen: never deforms
      area_[i] = N[i];
      continue;
    }
    Eigen::Matrix3d a = Eigen::Matrix3d::Zero(), b = Eigen::Matrix3d::Zero();
    for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
      const Index j = *jp;
      if (j == i || p.material[j] != settings_.wall) continue;
      const Vec3 x0 = w.domain.displacement(X[i], X[j]);
      const double r0 = x0.norm();
      if (!(r0 < re) || r0 == 0.0) continue;  // reference neighbours only
      const double wt = weight(r0, re);
      a += wt * w.domain.displacement(p.position[i], p.position[j]) * x0.transpose();
      b += wt * x0 * x0.transpose();
    }
    if (flat) a(2, 2) = b(2, 2) = 1.0;
    Vec3 s = N[i];
    const Eigen::FullPivLU<Eigen::Matrix3d> lu_b(b);
    if (lu_b.isInvertible()) {
      const Eigen::Matrix3d f = a * lu_b.inverse();
      const double j = f.determinant();
      if (j > 0.0 && std::isfinite(j)) {
        const Vec3 t = j * f.inverse().transpose() * N[i];  // Nanson: n da = J F^-T N dA
        if (t.allFinite()) s = t;
      }
    }
    area_[i] = s;
  }
}

void Bleeding::end_step(const EffectContext& ctx, EventLog& events) {
  World& w = ctx.world;
  auto& p = w.particles;
  const double t = w.time + ctx.dt;  // the state after this step
  lining_now(ctx);
  auto& leaked = p.scalar_field(kLeaked);
  auto& winding = p.scalar_field(kWinding);
  const auto n = static_cast<Index>(p.size());
  lining_x_.clear();
  lining_s_.clear();
  for (Index i = 0; i < n; ++i) {
    if (area_[i].squaredNorm() > 0.0)
      lining_x_.push_back(p.position[i]), lining_s_.push_back(area_[i]);
  }
  const int d = w.dimension();
  fresh_.assign(n, 0);
  int count = 0;
#pragma omp parallel for schedule(dynamic, 64) reduction(+ : count)
  for (Index i = 0; i < n; ++i) {
    if (p.material[i] != settings_.blood || p.kind[i] != ParticleKind::Fluid || leaked[i] != 0.0)
      continue;
    winding[i] = raw_winding(lining_x_, lining_s_, p.position[i], d) / w0_;
    if (winding[i] < settings_.threshold) {
      leaked[i] = 1.0;
      fresh_[i] = 1;
      ++count;
    }
  }
  if (count > 0) {
    Vec3 sum = Vec3::Zero();
    for (Index i = 0; i < n; ++i) {
      if (fresh_[i]) sum += p.position[i];
    }
    window_.push_back({t, count, sum});
    leaked_particles_ += static_cast<std::size_t>(count);
    leaked_volume_ += count * particle_volume_;
    last_leak_ = t;
  }
  // The rate window: leaks within the last report_interval.
  while (!window_.empty() && window_.front().time <= t - settings_.report_interval) {
    window_.pop_front();
  }
  int in_window = 0;
  Vec3 where = Vec3::Zero();
  for (const auto& l : window_) in_window += l.count, where += l.position_sum;
  if (in_window > 0) last_position_ = where / in_window;
  const double rate = in_window * particle_volume_ / settings_.report_interval;
  const auto volume_text = [&] {
    return "rate " + std::to_string(rate) + ", total " + std::to_string(leaked_volume_) +
           (w.dimension() == 2 ? " m^2" : " m^3") + " (" + std::to_string(leaked_particles_) +
           " particles)";
  };
  if (!bleeding_ && count > 0) {
    bleeding_ = true;
    last_report_ = t;
    events.emit(t, "bleeding_start", "bleeding started: " + volume_text(), last_position_, rate,
                leaked_volume_);
  } else if (bleeding_ && t - last_leak_ > settings_.stop_after) {
    bleeding_ = false;
    events.emit(t, "bleeding_stop",
                "bleeding stopped (no leak for " + std::to_string(settings_.stop_after) +
                    " s): total " + std::to_string(leaked_volume_),
                last_position_, 0.0, leaked_volume_);
  } else if (bleeding_ && t - last_report_ >= settings_.report_interval - 1e-12) {
    last_report_ = t;
    events.emit(t, "bleeding_ongoing", "bleeding: " + volume_text(), last_position_, rate,
                leaked_volume_);
  }
}

}  // namespace mps
