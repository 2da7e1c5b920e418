<?xml version="1.0"?>
<package format="2">
  <name>mps_sim</name>
  <version>0.1.0</version>
  <description>
    MPS (Moving Particle Semi-implicit) simulation of blood in an elastic vessel pushed by surgical
    tools, with a ROS-free core engine and an offline runner (mps_run).
  </description>
  <maintainer email="mps_sim@example.org">mps_sim developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
  <depend>roscpp</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>std_srvs</depend>
  <depend>tf2_ros</depend>
  <depend>diagnostic_updater</depend>
  <depend>nodelet</depend>
  <build_depend>eigen</build_depend>
  <depend>yaml-cpp</depend>
  <depend>suitesparse</depend>
  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <exec_depend>rosbag</exec_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
