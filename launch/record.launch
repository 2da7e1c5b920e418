<!-- Records the node's outputs: status, the four clouds, every tool's wrench and frame (tf),
     bleeding and other events.

       roslaunch mps_sim record.launch output:=/tmp/run.bag      one file, exactly that name
       roslaunch mps_sim record.launch prefix:=/tmp/mps_sim      /tmp/mps_sim_<date>.bag

     Subscribing to the clouds makes the node build them (at ~cloud_rate): a few hundred kB/s for
     the 2D scenes. Stop with Ctrl-C (SIGINT): rosbag closes the bag properly. -->
<launch>
  <arg name="output" default=""/>
  <arg name="prefix" default="mps_sim"/>
  <arg name="topics" default="/status /clouds/fluid /clouds/solid /clouds/elastic /clouds/tools /bleeding /events /tf /tf_static"/>
  <arg name="wrenches" default="/tools/.*/wrench"/>   <!-- a regular expression -->

  <node if="$(eval output != '')" pkg="rosbag" type="record" name="record_outputs" output="screen"
        args="-O $(arg output) $(arg topics) -e '$(arg wrenches)'"/>
  <node unless="$(eval output != '')" pkg="rosbag" type="record" name="record_outputs"
        output="screen" args="-o $(arg prefix) $(arg topics) -e '$(arg wrenches)'"/>
</launch>
