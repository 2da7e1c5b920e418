// rostest (test/ros/tf_source.test): mps_sim_node in lock-step mode with ~pose_source tf. The
// test publishes the probe's frame (world -> probe_link) on /tf along the press trajectory, one
// transform at a time, waiting for the wrench of each stamp. The node reads the
// latest transform at each step tick: every wrench must be bit-identical to the engine's fed the
// same poses at the same sim times (offline_press.hpp), as the topic path's are
// (ros_lockstep_test): the tool followed its frame.
#include <geometry_msgs/TransformStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <tf2_msgs/TFMessage.h>

#include "node_client.hpp"
#include "offline_press.hpp"

namespace {

constexpr double kRate = 50.0;
constexpr int kPoses = 26;  // 0 .. 0.5 s: the approach and the first of the press
constexpr double kX = 0.15;

TEST(TfSource, ToolFollowsItsFrameAsFromTheTopic) {
  mps_test::NodeClient client;
  ASSERT_TRUE(client.connect(60.0, false)) << "mps_sim_node did not come up";
  // A plain /tf publisher (what tf2_ros::TransformBroadcaster wraps), so that the test can wait
  // for the node's tf listener to subscribe: a transform sent before that would be lost.
  ros::NodeHandle nh;
  ros::Publisher tf_pub = nh.advertise<tf2_msgs::TFMessage>("/tf", 100);
  ASSERT_TRUE(client.wait_for([&] { return tf_pub.getNumSubscribers() > 0; }, 30.0))
      << "the node's tf listener did not subscribe to /tf";
  client.clear_samples();
  for (int k = 0; k < kPoses; ++k) {
    const double t = k / kRate;
    geometry_msgs::TransformStamped tr;
    tr.header.stamp = mps_test::stamp_at(t);
    tr.header.frame_id = "world";
    tr.child_frame_id = "probe_link";
    tr.transform.translation.x = kX;
    tr.transform.translation.y = mps_test::press_y(t);
    tr.transform.rotation.w = 1.0;
    tf2_msgs::TFMessage msg;
    msg.transforms.push_back(tr);
    client.mark();
    tf_pub.publish(msg);
    if (k == 0) {  // the first transform anchors the clock: no step
      client.wait_for([] { return false; }, 0.3);
      continue;
    }
    ASSERT_TRUE(client.wait_for_wrench_at(t)) << "no wrench for the transform at t = " << t;
  }
  mps_test::expect_bit_identical(client.samples(), mps_test::offline_press(kPoses, kRate, kX));
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "tf_source_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
