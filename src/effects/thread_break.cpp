#include "mps_sim/effects/thread_break.hpp"

#include <numeric>

namespace mps {

std::unique_ptr<Effect> ThreadBreak::create(const ParamReader& params, World& world) {
  params.expect_keys({"type", "material", "tools", "reach"});
  const std::string m = params.text("material");
  const Index material = world.material_index(m);
  if (material < 0) params.fail("material", "unknown material '" + m + "'");
  if (world.materials[material].behaviour != Behaviour::Fluid) {
    params.fail("material", "material '" + m + "' is not a fluid");
  }
  const auto tools = params.names("tools");
  if (tools.size() != 2) params.fail("tools", "expected the two tools that hold the thread");
  int index[2];
  for (int k = 0; k < 2; ++k) {
    index[k] = world.tools.find(tools[k]);
    if (index[k] < 0) params.fail("tools", "unknown tool '" + tools[k] + "'");
  }
  const double reach = params.positive("reach", 3.0) * world.spacing;
  const double separation =
      (world.tools.tool(index[1]).pose.position - world.tools.tool(index[0]).pose.position).norm();
  return std::make_unique<ThreadBreak>(material, index[0], index[1], reach, separation);
}

bool ThreadBreak::bridged(const EffectContext& ctx) {
  const World& w = ctx.world;
  const auto& p = w.particles;
  const auto& nb = ctx.ops.neighbors();
  const auto n = static_cast<Index>(p.size());
  const auto& tool = p.scalar_field(ToolSet::kToolIndex);
  const double link2 = w.re_number_density() * w.re_number_density();
  const double reach2 = reach_ * reach_;
  parent_.resize(n);
  std::iota(parent_.begin(), parent_.end(), 0);
  const auto find = [&](Index i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  };
  const auto in_thread = [&](Index i) {
    return p.material[i] == material_ && moves_freely(p.kind[i]);
  };
  touches_.assign(n, 0);
  for (Index i = 0; i < n; ++i) {
    if (!in_thread(i)) continue;
    for (const Index* jp = nb.begin(i); jp != nb.end(i); ++jp) {
      const Index j = *jp;
      const double d2 = w.domain.displacement(p.position[i], p.position[j]).squaredNorm();
      if (in_thread(j) && d2 < link2) {
        const Index a = find(i), b = find(j);
        if (a != b) parent_[a] = b;
      } else if (d2 < reach2) {
        const int k = static_cast<int>(tool[j]);
        if (k == tool_a_) touches_[i] |= 1;
        if (k == tool_b_) touches_[i] |= 2;
      }
    }
  }
  for (Index i = 0; i < n; ++i) {  // fold each particle's contacts into its part's root
    if (!in_thread(i) || touches_[i] == 0) continue;
    const Index r = find(i);
    if (r != i) touches_[r] |= touches_[i];
  }
  for (Index i = 0; i < n; ++i) {
    if (in_thread(i) && find(i) == i && touches_[i] == 3) return true;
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
