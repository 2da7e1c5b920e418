#pragma once
// A running simulation that an outside clock drives (the ROS node): it advances the scene to a
// requested time in bounded batches of steps, remembers a failure instead of throwing, and can be
// reset by reloading the scene. ROS-free, so the node's time keeping is tested without a roscore.
#include <string>
#include <vector>

#include "mps_sim/scene/scene.hpp"

namespace mps {

struct AdvanceResult {
  int steps = 0;
  bool reached = false;  // world.time is at the target
  StepReport last;       // the last step's report (if steps > 0)
  int rollbacks = 0;
};

class Session {
 public:
  Session(std::string scene_file, LoadOptions options);

  // Steps until world.time reaches target (the last step is shortened to land on it), taking at
  // most max_steps. Does nothing once failed.
  AdvanceResult advance_to(double target, int max_steps);
  void reset();  // reloads the scene file
  // Cuts the elastic wall now (Elasticity::cut: the bonds passing within radius of point break,
  // taking effect from the next step), logs a `wall_cut` event and returns the bonds broken.
  // Throws std::invalid_argument for a point that is not finite or a radius <= 0, and
  // std::runtime_error when the scene has no elasticity effect.
  int cut(const Vec3& point, double radius);

  Scene& scene() { return scene_; }
  const Scene& scene() const { return scene_; }
  World& world() { return *scene_.world; }
  const World& world() const { return *scene_.world; }
  Stepper& stepper() { return *scene_.stepper; }
  const std::string& failure() const { return failure_; }  // empty while healthy

 private:
  std::string file_;
  LoadOptions options_;
  EffectRegistry registry_;
  Scene scene_;
  std::string failure_;
};

}  // namespace mps
