#pragma once
// The probe press of the rostests run by the engine alone, without ROS: tool_press_2d loaded in an
// mps::Session, the probe's poses (x, press_y(t)) at t = k / rate fed at the sim times the node
// derives from their stamps ((stamp - first stamp) in ROS's nanoseconds), and the session stepped
// to each stamp one step at a time, as the node does in lock-step. One wrench per step, in the
// layout of NodeClient's samples, so a test compares the node's wrenches with these bit for bit.
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <algorithm>
#include <string>
#include <vector>

#include "mps_sim/app/session.hpp"
#include "node_client.hpp"

namespace mps_test {

inline std::vector<Sample> offline_press(int poses, double rate, double x) {
  mps::Session session(std::string(MPS_SOURCE_DIR) + "/config/scenes/tool_press_2d.yaml",
                       mps::LoadOptions{});
  mps::World& w = session.world();
  const int probe = w.tools.find("probe");
  w.tools.clear_timeline(probe);
  std::vector<Sample> out;
  for (int k = 0; k < poses; ++k) {
    const double t = k / rate;
    const double sim_t = (stamp_at(t) - stamp_at(0.0)).toSec();
    mps::Pose pose;
    pose.position = mps::Vec3(x, press_y(t), 0.0);
    if (!w.tools.add_pose(probe, std::max(sim_t, w.time + 1e-9), pose).empty()) return {};
    while (w.time < sim_t - 1e-9) {
      session.advance_to(sim_t, 1);
      Sample s;
      // The node stamps a wrench origin + world.time; the test reads it back as stamp - T0.
      s.t = (stamp_at(0.0) + ros::Duration(w.time) - stamp_at(0.0)).toSec();
      s.wrench.force.x = w.tools.tool(probe).wrench.force.x();
      s.wrench.force.y = w.tools.tool(probe).wrench.force.y();
      s.wrench.torque.z = w.tools.tool(probe).wrench.torque.z();
      out.push_back(s);
    }
  }
  return out;
}

// Every wrench of the node equal to the engine's, step by step (gtest assertions).
inline void expect_bit_identical(const std::vector<Sample>& node,
                                 const std::vector<Sample>& offline) {
  ASSERT_EQ(offline.size(), node.size()) << "steps";
  for (std::size_t k = 0; k < node.size(); ++k) {
    ASSERT_EQ(offline[k].t, node[k].t) << "step " << k;
    ASSERT_EQ(offline[k].wrench.force.x, node[k].wrench.force.x) << "t = " << node[k].t;
    ASSERT_EQ(offline[k].wrench.force.y, node[k].wrench.force.y) << "t = " << node[k].t;
    ASSERT_EQ(offline[k].wrench.torque.z, node[k].wrench.torque.z) << "t = " << node[k].t;
  }
}

}  // namespace mps_test
