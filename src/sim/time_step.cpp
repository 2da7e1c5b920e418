#include "mps_sim/sim/time_step.hpp"

#include <algorithm>

namespace mps {

TimeStepLimit time_step_limit(const World& world, const Pipeline& pipeline,
                              const TimeStepSettings& settings) {
  const auto& ts = settings;
  TimeStepLimit limit{ts.dt, ts.adaptive ? "max_dt" : "fixed"};
  if (ts.adaptive) {
    // A tool moving faster than the flow sweeps particles over more than `courant` l0 per step
    // just the same: its particles count (their velocity is the last step's motion).
    double umax = 0.0;
    const auto& p = world.particles;
    const auto moves = [&](std::size_t i) {
      return has_dynamics(p.kind[i]) ||
             world.materials[p.material[i]].behaviour == Behaviour::KinematicTool;
    };
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (moves(i)) umax = std::max(umax, p.velocity[i].norm());
    }
    if (umax > 0.0 && ts.courant * world.spacing / umax < limit.dt) {
      limit = {ts.courant * world.spacing / umax, "courant"};
    }
    for (const auto& e : pipeline) {
      const TimeStepLimit l = e->time_step_limit(world);
      if (l.dt < limit.dt) limit = l;
    }
  }
  return limit;
}

}  // namespace mps
