#include "mps_sim/core/tool_set.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "mps_sim/core/world.hpp"

namespace mps {

int ToolSet::add_tool(World& world, Tool tool, const std::vector<Vec3>& local_points,
                      const std::vector<ParticleKind>& kinds) {
  auto& p = world.particles;
  if (!p.has_field(kToolIndex)) {
    p.add_scalar_field(kToolIndex, -1.0);
    p.add_vector_field(kToolLocal);
  }
  const int k = static_cast<int>(tools_.size());
  for (std::size_t n = 0; n < local_points.size(); ++n) {
    const Index i = p.add(tool.pose.apply(local_points[n]), kinds[n], tool.material);
    p.scalar_field(kToolIndex)[i] = k;
    p.vector_field(kToolLocal)[i] = local_points[n];
  }
  tool.particles = local_points.size();
  tool.last = {world.time, tool.pose};
  tools_.push_back(std::move(tool));
  clamp_reported_.push_back(-1e300);
  return k;
}

int ToolSet::find(const std::string& name) const {
  for (std::size_t k = 0; k < tools_.size(); ++k) {
    if (tools_[k].name == name) return static_cast<int>(k);
  }
  return -1;
}

std::string ToolSet::add_pose(int k, double time, Pose pose) {
  Tool& tool = tools_.at(k);
  if (!std::isfinite(time)) return "non-finite stamp";
  if (!pose.position.allFinite()) return "non-finite position";
  if (!pose.orientation.coeffs().allFinite()) return "non-finite orientation";
  const double qn = pose.orientation.norm();
  if (qn < 1e-9) return "zero quaternion";
  pose.orientation.coeffs() /= qn;
  const double last = tool.timeline.empty() ? tool.last.time : tool.timeline.back().time;
  if (time <= last) {
    std::ostringstream why;
    why << "stamp " << time << " s is not after the last one (" << last << " s)";
    return why.str();
  }
  tool.timeline.push_back({time, pose});
  return "";
}

void ToolSet::place(World& world, int k, const Pose& pose) {
  Tool& tool = tools_.at(k);
  tool.pose = pose;
  tool.timeline.clear();
  tool.last = {world.time, pose};
  auto& p = world.particles;
  const auto& index = p.scalar_field(kToolIndex);
  const auto& local = p.vector_field(kToolLocal);
  for (std::size_t i = 0; i < p.size(); ++i) {
    if (static_cast<int>(index[i]) != k) continue;
    p.position[i] = pose.apply(local[i]);
    p.velocity[i].setZero();
  }
}

Pose ToolSet::target_at(const Tool& tool, double t) const {
  StampedPose last = tool.last;
  for (const auto& next : tool.timeline) {
    if (next.time <= t) {
      last = next;
      continue;
    }
    const double s = (t - last.time) / (next.time - last.time);
    return interpolate(last.pose, next.pose, std::clamp(s, 0.0, 1.0));
  }
  return last.pose;
}

void ToolSet::prepare_step(World& world, double dt, EventLog& events) {
  if (tools_.empty()) return;
  auto& p = world.particles;
  const double t1 = world.time + dt;
  std::vector<Pose>& to = target_;
  to.resize(tools_.size());
  contact_force_.assign(tools_.size(), Vec3::Zero());
  contact_torque_.assign(tools_.size(), Vec3::Zero());
  for (std::size_t k = 0; k < tools_.size(); ++k) {
    Tool& tool = tools_[k];
    const Pose from = tool.pose;
    to[k] = target_at(tool, t1);
    while (!tool.timeline.empty() && tool.timeline.front().time <= t1) {
      tool.last = tool.timeline.front();
      tool.timeline.pop_front();
    }
    // Teleport guard: no tool point moves faster than max_speed.
    const double extent = 0.5;  // rotation is bounded through a 0.5 m lever arm
    const double angle = from.orientation.angularDistance(to[k].orientation);
    const double travel = (to[k].position - from.position).norm() + angle * extent;
    if (travel > tool.max_speed * dt) {
      const double s = tool.max_speed * dt / travel;
      to[k] = interpolate(from, to[k], s);
      if (world.time - clamp_reported_[k] > 1.0) {
        clamp_reported_[k] = world.time;
        std::ostringstream msg;
        msg << "tool " << tool.name << " asked to move " << travel << " m in " << dt
            << " s: moving at its max_speed " << tool.max_speed << " m/s instead";
        events.emit(world.time, "tool_clamped", msg.str(), to[k].position, travel / dt);
      }
    }
    tool.pose = to[k];
  }
  const auto& index = p.scalar_field(kToolIndex);
  const auto& local = p.vector_field(kToolLocal);
  const auto n = static_cast<Index>(p.size());
#pragma omp parallel for schedule(static)
  for (Index i = 0; i < n; ++i) {
    const int k = static_cast<int>(index[i]);
    if (k < 0) continue;
    p.velocity[i] = (to[k].apply(local[i]) - p.position[i]) / dt;
  }
}

void ToolSet::add_contact_reaction(int tool, const Vec3& force, const Vec3& torque) {
  contact_force_[tool] += force;
  contact_torque_[tool] += torque;
}

}  // namespace mps
