#include "mps_sim/app/session.hpp"

#include <stdexcept>

#include "mps_sim/effects/elasticity.hpp"

namespace mps {

Session::Session(std::string scene_file, LoadOptions options)
    : file_(std::move(scene_file)),
      options_(std::move(options)),
      registry_(EffectRegistry::builtin()),
      scene_(load_scene(file_, registry_, options_)) {}

AdvanceResult Session::advance_to(double target, int max_steps) {
  AdvanceResult r;
  World& w = world();
  // A step shorter than this is not worth taking: the target counts as reached.
  const double tolerance = 1e-9;
  while (failure_.empty() && r.steps < max_steps && w.time < target - tolerance) {
    try {
      r.last = scene_.stepper->step(target - w.time);
    } catch (const SimulationFailure& e) {
      failure_ = e.what();
      break;
    }
    ++r.steps;
    r.rollbacks += r.last.rollbacks;
  }
  r.reached = w.time >= target - tolerance;
  return r;
}

int Session::cut(const Vec3& point, double radius) {
  Elasticity* elasticity = nullptr;
  for (const auto& e : stepper().pipeline()) {
    if (auto* el = dynamic_cast<Elasticity*>(e.get())) elasticity = el;
  }
  if (!elasticity) throw std::runtime_error("the scene has no elastic solid to cut");
  const int broken = elasticity->cut(world(), point, radius);  // checks point and radius
  stepper().events().emit(world().time, "wall_cut",
                          "cut request broke " + std::to_string(broken) + " bond(s) within " +
                              std::to_string(1e3 * radius) + " mm",
                          point, static_cast<double>(broken));
  return broken;
}

void Session::reset() {
  scene_ = load_scene(file_, registry_, options_);
  failure_.clear();
}

}  // namespace mps
