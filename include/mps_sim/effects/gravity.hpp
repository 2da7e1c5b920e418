#pragma once
// Body force K of Eq. 15: a uniform acceleration on every fluid and elastic solid particle.
#include <memory>

#include "mps_sim/effects/effect.hpp"

namespace mps {

class Gravity : public Effect {
 public:
  struct Settings {
    Vec3 g = Vec3::Zero();  // m/s^2
  };
  explicit Gravity(const Settings& settings) : g_(settings.g) {}

  std::string name() const override { return "gravity"; }
  void add_acceleration(const EffectContext& ctx, std::vector<Vec3>& acc) override;
  void add_solid_acceleration(const SolidContext& ctx, std::vector<Vec3>& acc) override;
  const Vec3& g() const { return g_; }
  Vec3 uniform_acceleration() const override { return g_; }

 private:
  Vec3 g_;
};

}  // namespace mps
