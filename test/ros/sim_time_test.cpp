// rostest (test/ros/sim_time.test): mps_sim_node in realtime mode with use_sim_time, the test
// publishing /clock, so that ROS time moves only when the test says:
//  - the clock drives the simulation: it runs ~delay (0.1 s) behind ROS time and stops when the
//    clock stops (sim time exactly clock - origin - delay, since the last step is shortened to
//    land on it);
//  - ~pause: no simulated time passes while paused, however far the clock goes; after resuming the
//    simulation follows the clock again, delay behind it, from where it paused;
//  - interpolation of incoming poses: two poses stamped ahead of the simulation, and the probe in
//    every tool cloud between their stamps is where linear interpolation puts it (to the float
//    precision of the cloud).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>
#include <sensor_msgs/PointCloud2.h>
#include <sensor_msgs/point_cloud2_iterator.h>
#include <std_srvs/SetBool.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "node_client.hpp"

namespace {

using mps_test::NodeClient;

constexpr double kDelay = 0.1;  // ~delay, the node's default
constexpr double kX = 0.15;     // the probe's x in tool_press_2d

struct ToolCloud {
  double t;      // sim time (stamp - origin)
  double min_y;  // the lowest tool particle
};

class SimTime : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    client_ = new NodeClient;
    clock_pub_ = new ros::Publisher(client_->nh().advertise<rosgraph_msgs::Clock>("/clock", 10));
  }
  static void TearDownTestSuite() {
    delete clock_pub_;
    delete client_;
  }
  static void set_clock(double t) {
    rosgraph_msgs::Clock c;
    c.clock = ros::Time(t);
    clock_pub_->publish(c);
  }
  // Waits for a status whose sim time is t (to 1e-9): the node has stepped exactly there.
  static bool wait_for_sim_time(double t, double timeout = 60.0) {
    return client_->wait_for(
        [&] {
          return !client_->statuses().empty() &&
                 std::abs(client_->statuses().back().sim_time - t) < 1e-9;
        },
        timeout);
  }
  static double sim_time() {
    return client_->statuses().empty() ? std::nan("") : client_->statuses().back().sim_time;
  }
  // ROS time of sim time 0 (status stamps are origin + sim time once the clock is anchored).
  static double origin() {
    const auto& s = client_->statuses().back();
    return s.header.stamp.toSec() - s.sim_time;
  }
  static bool pause(bool on) {
    std_srvs::SetBool srv;
    srv.request.data = on;
    return ros::service::call("mps_sim/pause", srv) && srv.response.success;
  }

  static NodeClient* client_;
  static ros::Publisher* clock_pub_;
};
NodeClient* SimTime::client_ = nullptr;
ros::Publisher* SimTime::clock_pub_ = nullptr;

TEST_F(SimTime, ClockDrivesTheSimulation) {
  ASSERT_TRUE(client_->connect()) << "mps_sim_node did not come up";
  ASSERT_TRUE(client_->wait_for([&] { return clock_pub_->getNumSubscribers() > 0; }, 30.0))
      << "the node does not listen to /clock";
  set_clock(100.0);  // anchors sim time 0 at ROS time 100
  ASSERT_TRUE(client_->wait_for_statuses(3));
  EXPECT_EQ(sim_time(), 0.0) << "the simulation must not run ahead of the clock minus delay";
  set_clock(100.5);
  ASSERT_TRUE(wait_for_sim_time(0.5 - kDelay)) << "sim time " << sim_time();
  EXPECT_NEAR(origin(), 100.0, 1e-6);
  // The clock holds: so does the simulation, whatever the wall clock does.
  ros::WallDuration(0.5).sleep();
  ASSERT_TRUE(client_->wait_for_statuses(3));
  for (const auto& s : client_->statuses()) EXPECT_EQ(s.sim_time, 0.5 - kDelay);
}

TEST_F(SimTime, PauseStopsSimulatedTimeAndResumeFollowsTheClock) {
  ASSERT_NEAR(sim_time(), 0.4, 1e-9) << "needs ClockDrivesTheSimulation";
  ASSERT_TRUE(pause(true));
  set_clock(101.0);  // half a second of ROS time while paused
  ros::WallDuration(0.5).sleep();
  ASSERT_TRUE(client_->wait_for_statuses(5));
  for (const auto& s : client_->statuses()) {
    EXPECT_TRUE(s.paused);
    EXPECT_EQ(s.sim_time, 0.4) << "simulated time passed while paused";
  }
  ASSERT_TRUE(pause(false));
  // Resuming re-anchors the clock at now: sim time 0.4 is ROS time 101.0, and the simulation waits
  // for the clock to get delay ahead of it again.
  ASSERT_TRUE(client_->wait_for(
      [&] {
        return !client_->statuses().empty() && !client_->statuses().back().paused &&
               std::abs(origin() - 100.6) < 1e-6;
      },
      10.0))
      << "origin " << origin();
  EXPECT_EQ(sim_time(), 0.4);
  set_clock(101.3);
  ASSERT_TRUE(wait_for_sim_time(0.4 + 0.3 - kDelay)) << "sim time " << sim_time();
}

TEST_F(SimTime, PosesAreInterpolatedBetweenTheirStamps) {
  ASSERT_NEAR(sim_time(), 0.6, 1e-9) << "needs the tests before";
  const double t0 = origin();
  std::vector<ToolCloud> clouds;
  ros::Subscriber sub = client_->nh().subscribe<sensor_msgs::PointCloud2>(
      "clouds/tools", 100, [&](const sensor_msgs::PointCloud2ConstPtr& c) {
        double y = std::numeric_limits<double>::infinity();
        for (sensor_msgs::PointCloud2ConstIterator<float> it(*c, "y"); it != it.end(); ++it) {
          y = std::min(y, static_cast<double>(*it));
        }
        clouds.push_back({c->header.stamp.toSec() - t0, y});
      });
  ASSERT_TRUE(client_->wait_for([&] { return sub.getNumPublishers() > 0; }, 10.0));
  // The probe rests at y = 0.20 (its scene pose). Two poses ahead of the simulation: at 0.65 s
  // still 0.20, at 0.75 s 0.18 m.
  const double ta = 0.65, tb = 0.75, ya = 0.20, yb = 0.18;
  geometry_msgs::PoseStamped m;
  m.header.frame_id = "world";
  m.pose.orientation.w = 1.0;
  m.pose.position.x = kX;
  m.header.stamp = ros::Time(t0 + ta);
  m.pose.position.y = ya;
  client_->publish(m);
  m.header.stamp = ros::Time(t0 + tb);
  m.pose.position.y = yb;
  client_->publish(m);
  ros::WallDuration(0.3).sleep();  // the poses reach the node before the clock moves on
  ros::spinOnce();
  set_clock(t0 + 0.7 + kDelay);  // the simulation to 0.70 s, between the two stamps
  ASSERT_TRUE(wait_for_sim_time(0.7)) << "sim time " << sim_time();
  client_->wait_for([] { return false; }, 0.3);  // the last clouds
  // The lowest tool particle sits a fixed offset above the pose's tip: from the clouds at rest.
  double offset = std::nan("");
  for (const auto& c : clouds) {
    if (c.t <= ta + 1e-9) offset = c.min_y - ya;
  }
  ASSERT_TRUE(std::isfinite(offset)) << "no tool cloud before the first stamp";
  int between = 0;
  for (const auto& c : clouds) {
    if (c.t <= ta + 1e-6 || c.t > 0.7 + 1e-9) continue;
    const double expected = ya + (yb - ya) * (c.t - ta) / (tb - ta);
    EXPECT_NEAR(c.min_y - offset, expected, 2e-6) << "tool cloud at sim time " << c.t;
    ++between;
  }
  EXPECT_GT(between, 0) << "no tool cloud between the stamps (" << clouds.size() << " clouds)";
  std::printf("%d tool clouds between the stamps, offset of the lowest particle %.4f m\n", between,
              offset);
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "sim_time_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
