// mps_sim_node: the simulation as a ROS node (docs/ros.md).
#include <ros/ros.h>

#include "mps_sim/ros/sim_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "mps_sim");
  // Held for all of main: when the last NodeHandle goes (as when SimNode's constructor throws),
  // roscpp shuts down, rosconsole with it, and the fatal message below would never be printed.
  ros::NodeHandle nh, private_nh("~");
  try {
    mps_sim::SimNode node(nh, private_nh);
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("mps_sim: " << e.what());
    return 1;
  }
  return 0;
}
