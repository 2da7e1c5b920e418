#include "mps_sim/effects/bubble_watch.hpp"

#include <algorithm>
#include <string>

namespace mps {

BubbleWatch::BubbleWatch(World& world, const Settings& settings)
    : air_(settings.air),
      liquid_(settings.liquid),
      gone_share_(settings.gone_share),
      up_(settings.up.normalized()) {
  world.particles.add_scalar_field(kRelease);
  for (const auto m : world.particles.material) initial_air_ += m == air_;
  bubble_air_ = initial_air_;
}

// Whether particle i has a fluid particle of `material` within the number-density radius.
bool BubbleWatch::near(const EffectContext& ctx, Index i, Index material) const {
  const auto& p = ctx.world.particles;
  const double re2 = ctx.world.re_number_density() * ctx.world.re_number_density();
  for (const Index* jp = ctx.ops.neighbors().begin(i); jp != ctx.ops.neighbors().end(i); ++jp) {
    if (p.kind[*jp] != ParticleKind::Fluid || p.material[*jp] != material) continue;
    if (ctx.world.domain.displacement(p.position[i], p.position[*jp]).squaredNorm() < re2) {
      return true;
    }
  }
  return false;
}

// Whether particle i sees the sky: no liquid particle (other than itself) above it within l0 of
// its vertical. A free-surface particle under water borders a void in the water, not the
// atmosphere.
bool BubbleWatch::open_above(const World& w, Index i) const {
  const auto& p = w.particles;
  for (std::size_t j = 0; j < p.size(); ++j) {
    if (j == static_cast<std::size_t>(i) || p.kind[j] != ParticleKind::Fluid ||
        p.material[j] != liquid_) {
      continue;
    }
    const Vec3 r = w.domain.displacement(p.position[i], p.position[j]);
    const double height = r.dot(up_);
    if (height > 0.0 && (r - height * up_).squaredNorm() < w.spacing * w.spacing) return false;
  }
  return true;
}

// The bubble: the largest group of air particles connected within the number-density radius.
std::size_t BubbleWatch::largest_air_group(const EffectContext& ctx) {
  const auto& p = ctx.world.particles;
  const auto n = static_cast<Index>(p.size());
  const auto is_air = [&](Index i) {
    return p.kind[i] == ParticleKind::Fluid && p.material[i] == air_;
  };
  parts_.build(ctx.world, ctx.ops.neighbors(), ctx.world.re_number_density(), is_air);
  group_size_.assign(n, 0);
  std::size_t largest = 0;
  for (Index i = 0; i < n; ++i) {
    if (is_air(i)) largest = std::max(largest, ++group_size_[parts_.root(i)]);
  }
  return largest;
}

void BubbleWatch::end_step(const EffectContext& ctx, EventLog& events) {
  auto& p = ctx.world.particles;
  auto& release = p.scalar_field(kRelease);
  const double t = ctx.world.time + ctx.dt;
  Vec3 screen = Vec3::Zero(), opening = Vec3::Zero();
  int screen_count = 0, released = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const auto i = static_cast<Index>(k);
    if (p.kind[i] != ParticleKind::Fluid || !p.on_surface[i]) continue;
    if (p.material[i] == liquid_ && near(ctx, i, air_) && open_above(ctx.world, i)) {
      screen += p.position[i];
      ++screen_count;
    } else if (p.material[i] == air_ && (burst_ || open_above(ctx.world, i))) {
      release[i] = 1.0;
      opening = p.position[i];
      ++released;
    }
  }
  bubble_air_ = largest_air_group(ctx);
  if (screen_count > 0 && !screen_formed_) {
    screen_formed_ = true;
    events.emit(t, "screen_formed", "the bubble lifts a water screen above the free surface",
                screen / screen_count, screen_count);
  }
  if (released > 0 && !burst_) {
    burst_ = true;
    events.emit(t, "bubble_burst",
                "the water screen broke: the bubble's air reaches the atmosphere", opening,
                static_cast<double>(bubble_air_));
  }
  if (released > 0) {
    events.emit(t, "air_released", std::to_string(released) + " air particle(s) left the water",
                opening, released);
  }
  bubble_air_ -= std::min<std::size_t>(bubble_air_, released);
  if (burst_ && bubble_air_ <= gone_share_ * initial_air_ && !gone_) {
    gone_ = true;
    events.emit(t, "bubble_gone", "the bubble's air has left the water", opening,
                static_cast<double>(bubble_air_));
  }
}

}  // namespace mps
