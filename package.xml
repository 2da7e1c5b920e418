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

  <!-- ROS: the node, its messages and services, tf, the nodelet plugin -->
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
  <depend>pluginlib</depend>
  <!-- the launch files play the shipped trajectories and may open RViz -->
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>

  <!-- system libraries, by rosdep key. libnifti2-dev, libhypre-dev and libopenmpi-dev have no key
       in rosdistro: rosdep/mps_sim.yaml defines them (docs/architecture.md, Packaging). -->
  <build_depend>eigen</build_depend>
  <build_export_depend>eigen</build_export_depend>
  <depend>suitesparse</depend>
  <depend>yaml-cpp</depend>
  <depend>liburdfdom-dev</depend>
  <depend>assimp</depend>
  <depend>libopenvdb-dev</depend>
  <depend>libboost-iostreams-dev</depend>
  <depend>libnifti2-dev</depend>
  <depend>libhypre-dev</depend>
  <depend>libopenmpi-dev</depend>
  <!-- OpenMP: GCC's runtime (a clang build, scripts/fuzz.sh, uses libomp-dev) -->
  <depend>libgomp1</depend>

  <!-- the installed plot scripts -->
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>

  <test_depend>gtest</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>roslaunch</test_depend>

  <export>
    <nodelet plugin="${prefix}/nodelet_plugins.xml"/>
  </export>
</package>
