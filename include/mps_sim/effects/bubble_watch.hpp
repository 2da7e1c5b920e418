#pragma once
// The life of an air bubble in water (section 4 of the chapter, Fig. 3 and 5), watched after each
// step: an event detector in the pipeline that adds no force, and the outlet through which the
// bubble's air leaves. Each step, with the free-surface flags of this step:
//  - the bubble is the largest group of air particles connected within the number-density
//    radius; its particle count is the probe `bubble_air` (air that has broken away, without
//    surface tension for instance, no longer counts);
//  - the water screen is the water that the bubble lifts above the free surface: liquid
//    particles on the free surface that have an air particle within the number-density radius;
//    the first step with a screen emits `screen_formed` (position: the screen's centroid, value:
//    its particle count);
//  - an air particle on the free surface with no water above it (within l0 of its vertical,
//    `up`) touches the atmosphere: the screen has broken there. The first such step emits
//    `bubble_burst` (position: where, value: the bubble's air particles); such air particles
//    leave the simulation (the stepper removes them; `air_released` events count them). Before
//    the burst a free-surface air particle with water above it borders a void in the water, and
//    stays; after it, the collapsing cavity is open to the atmosphere and every free-surface air
//    particle leaves (kept, they were shot out of the closing cavity and blew the step up);
//  - after the burst, the step at which at most `gone_share` of the bubble's initial air is left
//    in it emits `bubble_gone` (value: the air particles left; a few can stay behind as
//    entrained droplets of air, of 4-6 particles in the 2D scene).
// Scene keys: docs/scene-reference.md, `type: bubble`.
#include <memory>
#include <vector>

#include "mps_sim/effects/effect.hpp"
#include "mps_sim/mps/connected_parts.hpp"

namespace mps {

class BubbleWatch : public Effect {
 public:
  struct Settings {
    Index air = -1;           // material of the bubble
    Index liquid = -1;        // the water
    double gone_share = 0.1;  // of the initial air, left in the bubble when it is gone
    Vec3 up = Vec3::UnitY();  // vertical (normalised here; not zero)
  };
  BubbleWatch(World& world, const Settings& settings);

  std::string name() const override { return "bubble"; }
  void end_step(const EffectContext& ctx, EventLog& events) override;

  bool screen_formed() const { return screen_formed_; }
  bool burst() const { return burst_; }
  bool gone() const { return gone_; }
  std::size_t bubble_air() const { return bubble_air_; }  // after the last step

 private:
  bool near(const EffectContext& ctx, Index i, Index material) const;
  bool open_above(const World& w, Index i) const;
  std::size_t largest_air_group(const EffectContext& ctx);

  Index air_, liquid_;
  double gone_share_;
  Vec3 up_;
  std::size_t initial_air_ = 0;
  std::size_t bubble_air_ = 0;
  bool screen_formed_ = false, burst_ = false, gone_ = false;
  ConnectedParts parts_;                 // of the air
  std::vector<std::size_t> group_size_;  // per part's root
};

}  // namespace mps
