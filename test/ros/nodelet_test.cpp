// rostest (test/ros/nodelet.test): the simulation loaded as the nodelet mps_sim/SimNodelet (the
// plugin found through package.xml's export, its library in the devel space) in lock-step mode.
// The test sends the probe press on tools/probe/pose, one pose at a time, waiting for the wrench
// of each stamp: every wrench must be bit-identical to the engine's fed the same poses at the same
// sim times (offline_press.hpp), as mps_sim_node's are (ros_lockstep_test).
#include <gtest/gtest.h>
#include <ros/ros.h>

#include "node_client.hpp"
#include "offline_press.hpp"

namespace {

constexpr double kRate = 50.0;
constexpr int kPoses = 26;  // 0 .. 0.5 s: the approach and the first of the press
constexpr double kX = 0.15;

TEST(Nodelet, LockstepWrenchesAreTheEngines) {
  mps_test::NodeClient client;
  ASSERT_TRUE(client.connect()) << "the nodelet did not come up";
  client.clear_samples();
  for (int k = 0; k < kPoses; ++k) {
    const double t = k / kRate;
    client.publish(t, kX, mps_test::press_y(t));
    if (k == 0) {  // the first pose anchors the clock: no step
      client.wait_for([] { return false; }, 0.3);
      continue;
    }
    ASSERT_TRUE(client.wait_for_wrench_at(t)) << "no wrench for the pose at t = " << t;
  }
  mps_test::expect_bit_identical(client.samples(), mps_test::offline_press(kPoses, kRate, kX));
}

}  // namespace

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "nodelet_test");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
