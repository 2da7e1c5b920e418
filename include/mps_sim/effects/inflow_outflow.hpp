#pragma once
// An inlet and an outlet for blood (docs/bleeding.md; the aorta scene):
//  - `inflow`: the fluid particles of `material` inside the box `region` are driven at the
//    prescribed velocity u(t) = speed (1 + amplitude sin(2 pi t / period)) along `direction`
//    (+x, -x, +y, ...; amplitude 0: steady). Whenever the upstream-most driven particle is 1.5 l0
//    or more inside the region's upstream face, a new layer of particles is created on the
//    lattice l0 upstream of it, so the region stays full and fluid enters at the flow rate u A.
//    The layer covers the inlet's cross-section: the lattice columns (along the flow) that the
//    blood fills in the region at the start. A round vessel's inlet is round, a channel's is
//    its width.
//  - `outflow`: fluid particles inside the box `region` leave the simulation (the stepper
//    removes the particles the effect releases).
// Both count the volume that passed (l0^d per particle): the probes `inflow_volume` and
// `outflow_volume`. A steady run has the two rates equal and the particle count bounded.
#include <array>
#include <memory>
#include <vector>

#include "mps_sim/effects/effect.hpp"

namespace mps {

struct FlowBox {
  Vec3 min = Vec3::Zero(), max = Vec3::Zero();
  bool contains(const Vec3& x, int dimension) const;
};

class Inflow : public Effect {
 public:
  struct Settings {
    Index material = 0;
    FlowBox region;
    int axis = 0;            // of the flow
    double sign = 1.0;       // +1: along +axis
    double speed = 0.0;      // m/s, mean
    double amplitude = 0.0;  // share of the speed
    double period = 1.0;     // s
  };
  // The cross-section is taken from the particles of `material` in the region (none: throws
  // std::invalid_argument).
  Inflow(World& world, const Settings& settings);

  std::string name() const override { return "inflow"; }
  void end_step(const EffectContext& ctx, EventLog& events) override;
  TimeStepLimit time_step_limit(const World& world) const override;

  double speed_at(double t) const;
  double volume() const { return volume_; }  // entered so far (m^3, m^2 in 2D)

 private:
  void add_layer(World& world, double depth, const Vec3& velocity);

  Settings settings_;
  double l0_;
  std::vector<std::array<double, 2>> cross_section_;  // the columns' transverse coordinates
  double volume_ = 0.0;
};

class Outflow : public Effect {
 public:
  struct Settings {
    Index material = 0;
    FlowBox region;
  };
  Outflow(World& world, const Settings& settings);

  std::string name() const override { return "outflow"; }
  void end_step(const EffectContext& ctx, EventLog& events) override;

  double volume() const { return volume_; }  // left so far

 private:
  Index material_;
  FlowBox region_;
  double volume_ = 0.0;
};

}  // namespace mps
