#pragma once
// Kinematic tools: rigid bodies of tool particles moved by poses (from a scene trajectory, or from
// ROS through the node), and the wrench the simulated bodies exert on each tool (measured by
// sim/tool_wrench.hpp).
//
// Tool particles are Wall particles (they take part in the pressure equation, so fluid feels them)
// whose velocity is set each step from the pose change; their tool-frame coordinates are a
// particle field, so they survive reordering. Poses arrive stamped; the tool follows the poses
// interpolated at the simulation time and holds the last one. A pose jump faster than the tool's
// max_speed is not injected at that speed: the tool moves towards it at max_speed.
#include <deque>
#include <string>
#include <vector>

#include "mps_sim/core/events.hpp"
#include "mps_sim/core/particles.hpp"
#include "mps_sim/core/pose.hpp"

namespace mps {

struct World;

struct Wrench {
  Vec3 force = Vec3::Zero();   // N (N/m in 2D), on the tool, in the tool frame
  Vec3 torque = Vec3::Zero();  // N m about the tool frame origin, in the tool frame
};

struct StampedPose {
  double time = 0.0;
  Pose pose;
};

class ToolSet {
 public:
  struct Tool {
    std::string name;
    std::string frame;  // tool frame name (ROS tf frame / topic)
    Index material = -1;
    double max_speed = 5.0;            // m/s
    Pose pose;                         // current pose (at world.time)
    std::deque<StampedPose> timeline;  // queued poses, increasing time
    StampedPose last;                  // the last pose passed (start of the current interpolation)
    Wrench wrench;                     // last measured
    std::size_t particles = 0;
  };

  // Field names on Particles.
  static constexpr const char* kToolIndex = "tool_index";  // -1 for particles of no tool
  static constexpr const char* kToolLocal = "tool_local";  // tool-frame coordinates

  // Adds a tool whose particles are the given tool-frame points (Wall or Dummy kind, e.g. dummy
  // for the core deeper than the wall layers); places them at tool.pose. Returns the tool index.
  int add_tool(World& world, Tool tool, const std::vector<Vec3>& local_points,
               const std::vector<ParticleKind>& kinds);

  std::size_t size() const { return tools_.size(); }
  const Tool& tool(int k) const { return tools_[k]; }
  int find(const std::string& name) const;  // -1 if none

  // Queues a target pose for time t. Returns an empty string if accepted, else why not (non-finite
  // values, zero quaternion, stamp not after the last queued one). Quaternions are normalised.
  std::string add_pose(int tool, double time, Pose pose);
  void clear_timeline(int tool) { tools_[tool].timeline.clear(); }
  // Sets the pose at once (reset): moves the particles there with zero velocity.
  void place(World& world, int tool, const Pose& pose);

  // Before a step from world.time to world.time + dt: sets tool particle velocities so that the
  // stepper's wall motion brings them to the pose at t + dt (clamped to max_speed).
  void prepare_step(World& world, double dt, EventLog& events);
  // Contact forces (Eq. 43, the contact effect) add their reaction on tool k during the step:
  // force and torque about the tool origin in the world frame, already weighted by their share
  // of the step. The tool's wrench is measured after the pressure correction
  // (sim/tool_wrench.hpp), which adds these to the fluid's pressure force.
  void add_contact_reaction(int tool, const Vec3& force, const Vec3& torque);
  // This step's contact reactions (one per tool once a step has been prepared; empty before).
  const std::vector<Vec3>& contact_forces() const { return contact_force_; }
  const std::vector<Vec3>& contact_torques() const { return contact_torque_; }
  void set_wrench(int tool, const Wrench& wrench) { tools_[tool].wrench = wrench; }

 private:
  Pose target_at(const Tool& tool, double t) const;
  std::vector<Tool> tools_;
  std::vector<double> clamp_reported_;  // sim time of the last clamp event per tool (throttle)
  std::vector<Pose> target_;            // per-step scratch: each tool's pose at t + dt
  std::vector<Vec3> contact_force_, contact_torque_;  // this step's contact reactions
};

}  // namespace mps
