// mps_sim_node: the simulation as a ROS node (see README, "The ROS node").
#include <ros/ros.h>

#include "mps_sim/ros/sim_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "mps_sim");
  try {
    mps_sim::SimNode node(ros::NodeHandle(), ros::NodeHandle("~"));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL_STREAM("mps_sim: " << e.what());
    return 1;
  }
  return 0;
}
