// rostest (test/ros/interactive.test): mps_sim_node in interactive mode on a scene slower than the
// wall clock. A client moves the probe down at a steady speed (poses at 50 Hz, stamped with the
// wall clock) for 8 s and reads the probe's simulated pose from tf (the node broadcasts each
// tool's frame). In realtime mode such a node would fall behind by (1 - real-time factor) of the
// elapsed time (at a factor of 0.3, 5.6 s after 8 s); in interactive mode the simulated probe
// must stay within a fixed lag of the newest pose, the status must say slow motion, and simulated
// time must never run ahead of the wall clock.
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_listener.h>

#include <algorithm>

#include "node_client.hpp"

namespace {

constexpr double kStartY = 0.20, kEndY = 0.12, kSeconds = 8.0;  // the probe's descent
constexpr double kRate = 50.0;                                  // poses per wall second

double commanded_y(double wall) {
  return kStartY + (kEndY - kStartY) * std::clamp(wall / kSeconds, 0.0, 1.0);
}

TEST(Interactive, FollowsTheNewestPoseInSlowMotion) {
  mps_test::NodeClient client;
  ASSERT_TRUE(client.connect()) << "mps_sim_node did not come up";
  tf2_ros::Buffer buffer;
  tf2_ros::TransformListener listener(buffer);

  const ros::WallTime start = ros::WallTime::now();
  double worst_lag = 0.0, lag_at_2s = -1.0, lag_at_end = -1.0;
  int samples = 0;
  for (int k = 0; k <= static_cast<int>(kSeconds * kRate); ++k) {
    const double wall = k / kRate;
    // Poses stamped at the wall time of sending (no use_sim_time); the node uses the newest.
    client.publish(wall, 0.15, commanded_y(wall));
    client.wait_for([&] { return (ros::WallTime::now() - start).toSec() >= wall + 1.0 / kRate; },
                    1.0);
    if (k % 10 != 0 || wall < 1.0) continue;  // sample at 5 Hz once the node is running
    if (!buffer.canTransform("world", "probe_link", ros::Time(0))) continue;
    const double y =
        buffer.lookupTransform("world", "probe_link", ros::Time(0)).transform.translation.y;
    // The wall time at which the client commanded the y the simulation shows: the lag.
    const double now = (ros::WallTime::now() - start).toSec();
    const double shown_at = (y - kStartY) / (kEndY - kStartY) * kSeconds;
    const double lag = now - shown_at;
    if (now >= 2.0) worst_lag = std::max(worst_lag, lag);  // after the node's speed estimate settles
    if (lag_at_2s < 0.0 && now >= 2.0) lag_at_2s = lag;
    lag_at_end = lag;
    ++samples;
  }
  ASSERT_GT(samples, 20) << "the probe's frame never appeared on tf";
  ASSERT_TRUE(client.wait_for_statuses(3));
  const mps_sim::SimStatus& s = client.statuses().back();
  const double wall = (ros::WallTime::now() - start).toSec();
  std::printf("interactive: real-time factor %.3f, sim time %.3f s after %.1f s of wall time, "
              "probe lag %.3f s at 2 s, %.3f s at the end, worst %.3f s\n",
              s.real_time_factor, s.sim_time, wall, lag_at_2s, lag_at_end, worst_lag);
  EXPECT_EQ(s.mode, "interactive");
  // The scene is built to be slower than the wall clock (max_dt 50 us): slow motion, said so.
  EXPECT_TRUE(s.slow_motion);
  EXPECT_LT(s.real_time_factor, 0.9);
  // Simulated time never runs ahead of the wall clock.
  EXPECT_LE(s.sim_time, wall + 0.05);
  // Bounded lag: the probe shows a pose at most 0.5 s old (a pose interval of 20 ms, a 10 ms
  // timer tick and a 50 ms step budget, with room for a loaded CI machine), and the lag does not
  // grow over the run (it would grow by about 4 s in realtime mode at a factor of 0.3).
  EXPECT_LT(worst_lag, 0.5);
  EXPECT_LT(lag_at_end, lag_at_2s + 0.25);
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "interactive_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
