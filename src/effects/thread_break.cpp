#include "mps_sim/effects/thread_break.hpp"

namespace mps {

ThreadBreak::ThreadBreak(const World& world, const Settings& settings)
    : material_(settings.material),
      tool_a_(settings.tools[0]),
      tool_b_(settings.tools[1]),
      reach_(settings.reach * world.spacing),
      initial_separation_(
          (world.tools.tool(tool_b_).pose.position - world.tools.tool(tool_a_).pose.position)
              .norm()) {}

bool ThreadBreak::bridged(const EffectContext& ctx) {
  const World& w = ctx.world;
  const auto& p = w.particles;
  const auto& nb = ctx.ops.neighbors();
  const auto n = static_cast<Index>(p.size());
  const auto& tool = p.scalar_field(ToolSet::kToolIndex);
  const double reach2 = reach_ * reach_;
  const auto in_thread = [&](Index i) {
    return p.material[i] == material_ && moves_freely(p.kind[i]);
  };
  parts_.build(w, nb, w.re_number_density(), in_thread);
  touches_.assign(n, 0);
  for (Index i = 0; i < n; ++i) {  // each part's contacts with the tools, folded into its root
    if (!in_thread(i)) continue;
    char touches = 0;
    for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
      if (in_thread(*jp) ||
          w.domain.displacement(p.position[i], p.position[*jp]).squaredNorm() >= reach2) {
        continue;
      }
      const int k = static_cast<int>(tool[*jp]);
      if (k == tool_a_) touches |= 1;
      if (k == tool_b_) touches |= 2;
    }
    touches_[parts_.root(i)] |= touches;
  }
  for (Index i = 0; i < n; ++i) {
    if (in_thread(i) && parts_.root(i) == i && touches_[i] == 3) return true;
  }
  return false;
}

void ThreadBreak::end_step(const EffectContext& ctx, EventLog& events) {
  if (broken_ || bridged(ctx)) return;
  broken_ = true;
  const Vec3 a = ctx.world.tools.tool(tool_a_).pose.position;
  const Vec3 b = ctx.world.tools.tool(tool_b_).pose.position;
  const double stretch = (b - a).norm() - initial_separation_;
  events.emit(ctx.world.time + ctx.dt, "thread_broke",  // the state after this step
              "the thread between " + ctx.world.tools.tool(tool_a_).name + " and " +
                  ctx.world.tools.tool(tool_b_).name + " broke at a stretch of " +
                  std::to_string(1e3 * stretch) + " mm",
              0.5 * (a + b), stretch);
}

}  // namespace mps
