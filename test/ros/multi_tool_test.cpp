// rostest (test/ros/multi_tool.test): mps_sim_node in lock-step mode with two tools, the vessel
// section's support and jaw, each posed on its own topic. Lock-step advances to the newest stamp
// that every posed tool has reached: while the support's poses lag, the jaw's newer ones release
// no step; a support pose then releases the steps up to it and no further; each step publishes
// one wrench per tool, both stamped alike.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/WrenchStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>

#include <string>
#include <vector>

#include "node_client.hpp"

namespace {

using mps_test::spin_until;
using mps_test::stamp_at;

// One tool's topics: its poses out, the sim times (stamp - T0) of its wrenches in.
struct ToolTopics {
  ToolTopics(ros::NodeHandle& nh, const std::string& name)
      : pose(nh.advertise<geometry_msgs::PoseStamped>("tools/" + name + "/pose", 100)),
        wrench(nh.subscribe<geometry_msgs::WrenchStamped>(
            "tools/" + name + "/wrench", 1000,
            [this](const geometry_msgs::WrenchStampedConstPtr& m) {
              times.push_back((m->header.stamp - stamp_at(0.0)).toSec());
            })) {}
  void publish(double t, double y) {
    geometry_msgs::PoseStamped m;
    m.header.stamp = stamp_at(t);
    m.header.frame_id = "world";
    m.pose.position.y = y;
    m.pose.orientation.w = 1.0;
    pose.publish(m);
  }
  double latest() const { return times.empty() ? -1.0 : times.back(); }
  ros::Publisher pose;
  ros::Subscriber wrench;
  std::vector<double> times;
};

// The scene's rest poses (vessel_section_2d.yaml); the jaw moves down 0.5 mm per 20 ms.
constexpr double kSupportY = -0.0105;
constexpr double kJawY = 0.0105;

TEST(MultiTool, LockstepWaitsForTheToolThatLags) {
  ros::NodeHandle nh;
  ToolTopics support(nh, "support"), jaw(nh, "jaw");
  ASSERT_TRUE(spin_until(
      [&] {
        return support.pose.getNumSubscribers() > 0 && jaw.pose.getNumSubscribers() > 0 &&
               support.wrench.getNumPublishers() > 0 && jaw.wrench.getNumPublishers() > 0;
      },
      60.0))
      << "mps_sim_node did not come up";

  // t = 0 for both anchors the clock; then the jaw runs ahead to 0.04 s.
  support.publish(0.0, kSupportY);
  jaw.publish(0.0, kJawY);
  spin_until([] { return false; }, 0.3);
  jaw.publish(0.02, kJawY - 0.0005);
  jaw.publish(0.04, kJawY - 0.0010);
  spin_until([] { return false; }, 1.0);
  EXPECT_LE(jaw.latest(), 1e-9) << "stepped past the support's last stamp (0)";

  // The support reaches 0.02 s: the steps up to it, not to the jaw's 0.04.
  support.publish(0.02, kSupportY);
  ASSERT_TRUE(spin_until([&] { return jaw.latest() >= 0.02 - 1e-6; }, 60.0))
      << "no wrench at the support's stamp 0.02";
  spin_until([] { return false; }, 1.0);
  EXPECT_NEAR(jaw.latest(), 0.02, 1e-6) << "stepped past the support's last stamp (0.02)";

  // And to 0.04, where both have poses.
  support.publish(0.04, kSupportY);
  ASSERT_TRUE(spin_until([&] { return jaw.latest() >= 0.04 - 1e-6; }, 60.0))
      << "no wrench at the common stamp 0.04";
  ASSERT_TRUE(spin_until([&] { return support.times.size() == jaw.times.size(); }, 5.0));
  EXPECT_EQ(support.times, jaw.times) << "one wrench per tool per step, stamped alike";
  EXPECT_GT(jaw.times.size(), 2u);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "multi_tool_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
