#pragma once
// Break detection for a fluid thread held between two tools (the spinnability scene, section 5):
// an event detector in the pipeline, it adds no force. After each step the particles of the
// fluid `material` are split into connected parts, two particles being connected when they
// interact (closer than the number-density radius re: beyond it they exert no force on each
// other). While one part touches both tools (has a particle within `reach` of a particle of
// each: tool particles sit l0/2 inside a tool's surface and the fluid begins 0.5-1.5 l0 outside
// it, so the default is 3 l0), the thread holds; after the first step at which none does, it has
// broken: a `thread_broke` event gives the time, the midpoint between the tools' frames and, as its
// value, the stretch length at break,
//   stretch = |o_b - o_a| - |o_b - o_a|(t = 0),   o = the two tools' frame origins,
// how far the grips have moved apart. It fires once.
// Scene keys: docs/scene-reference.md, `type: thread_break`.
#include <array>
#include <memory>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/mps/connected_parts.hpp"

namespace mps {

class ThreadBreak : public Effect {
 public:
  struct Settings {
    Index material = -1;         // the fluid
    std::array<int, 2> tools{};  // the tools that hold the thread
    double reach = 3.0;          // in l0
  };
  // The stretch is measured from the tools' separation now.
  ThreadBreak(const World& world, const Settings& settings);

  std::string name() const override { return "thread_break"; }
  void end_step(const EffectContext& ctx, EventLog& events) override;

  bool broken() const { return broken_; }

 private:
  // Whether one connected part of the fluid touches both tools.
  bool bridged(const EffectContext& ctx);

  Index material_;
  int tool_a_, tool_b_;
  double reach_;
  double initial_separation_;
  bool broken_ = false;
  ConnectedParts parts_;
  std::vector<char> touches_;  // per part's root: bit 1 tool a, bit 2 tool b
};

}  // namespace mps
