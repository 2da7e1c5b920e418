#include "mps_sim/effects/inflow_outflow.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace mps {
namespace {

double particle_volume(const World& w) {
  return std::pow(w.spacing, w.dimension());
}

}  // namespace

bool FlowBox::contains(const Vec3& x, int dimension) const {
  for (int a = 0; a < dimension; ++a) {
    if (x[a] < min[a] || x[a] > max[a]) return false;
  }
  return true;
}

Inflow::Inflow(World& world, const Settings& settings) : settings_(settings), l0_(world.spacing) {
  // One entry per lattice column of the blood in the region (keyed by its rounded lattice
  // index; the entry keeps the exact coordinates of the lattice).
  const int a = settings_.axis, t1 = (a + 1) % 3, t2 = (a + 2) % 3;
  const auto& p = world.particles;
  std::set<std::pair<long long, long long>> seen;
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] != ParticleKind::Fluid || p.material[i] != settings_.material ||
        !settings_.region.contains(p.position[i], world.dimension())) {
      continue;
    }
    const double c1 = p.position[i][t1], c2 = p.position[i][t2];  // z is 0 in 2D
    if (seen.emplace(std::llround(c1 / l0_), std::llround(c2 / l0_)).second) {
      cross_section_.push_back({c1, c2});
    }
  }
  if (cross_section_.empty()) {
    throw std::invalid_argument(
        "the inlet region holds no particle of its material at the start (the inlet's "
        "cross-section is the blood's there)");
  }
}

double Inflow::speed_at(double t) const {
  return settings_.speed *
         (1.0 + settings_.amplitude * std::sin(2.0 * M_PI * t / settings_.period));
}

void Inflow::end_step(const EffectContext& ctx, EventLog& events) {
  (void)events;
  World& w = ctx.world;
  auto& p = w.particles;
  const double u = speed_at(w.time + ctx.dt);
  Vec3 velocity = Vec3::Zero();
  velocity[settings_.axis] = settings_.sign * u;
  const int a = settings_.axis;
  const double face = settings_.sign > 0.0 ? settings_.region.min[a] : settings_.region.max[a];
  // Distance of the upstream-most driven particle from the upstream face.
  double upstream = settings_.region.max[a] - settings_.region.min[a];
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == ParticleKind::Fluid && p.material[i] == settings_.material &&
        settings_.region.contains(p.position[i], w.dimension())) {
      p.velocity[i] = velocity;
      upstream = std::min(upstream, settings_.sign * (p.position[i][a] - face));
    }
  }
  // A new layer l0 upstream of it, as soon as it fits inside the face (its first lattice plane
  // lies l0/2 inside): the layers enter one l0 apart whatever the pressure did to the last.
  while (upstream >= 1.5 * l0_ - 1e-9 * l0_) {
    upstream -= l0_;
    add_layer(w, upstream, velocity);
  }
}

// One lattice layer over the inlet's cross-section, `depth` downstream of its upstream face.
void Inflow::add_layer(World& world, double depth, const Vec3& velocity) {
  const FlowBox& b = settings_.region;
  const int a = settings_.axis, t1 = (a + 1) % 3, t2 = (a + 2) % 3;
  const double face = settings_.sign > 0.0 ? b.min[a] : b.max[a];
  auto& p = world.particles;
  auto& initial = p.vector_field(kInitialPosition);
  for (const auto& [c1, c2] : cross_section_) {
    Vec3 x = Vec3::Zero();
    x[a] = face + settings_.sign * depth;
    x[t1] = c1;
    x[t2] = c2;
    const Index i = p.add(x, ParticleKind::Fluid, settings_.material);
    p.velocity[i] = velocity;
    initial[i] = x;
    volume_ += particle_volume(world);
  }
}

TimeStepLimit Inflow::time_step_limit(const World& world) const {
  // At most half a layer per step, so that layers are created one at a time.
  (void)world;
  return {0.5 * l0_ / (settings_.speed * (1.0 + settings_.amplitude)), "inflow"};
}

Outflow::Outflow(World& world, const Settings& settings)
    : material_(settings.material), region_(settings.region) {
  if (!world.particles.has_field(kRelease)) world.particles.add_scalar_field(kRelease);
}

void Outflow::end_step(const EffectContext& ctx, EventLog& events) {
  (void)events;
  auto& p = ctx.world.particles;
  auto& release = p.scalar_field(kRelease);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (p.kind[i] == ParticleKind::Fluid && p.material[i] == material_ &&
        region_.contains(p.position[i], ctx.world.dimension()) && release[i] == 0.0) {
      release[i] = 1.0;
      volume_ += particle_volume(ctx.world);
    }
  }
}

}  // namespace mps
