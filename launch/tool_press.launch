<!-- The 2D tool press: mps_sim_node on a scene with a kinematic tool, the probe's trajectory
     played from a shipped bag (optional), RViz (optional).

       roslaunch mps_sim tool_press.launch                   realtime, poses from the topic bag
       roslaunch mps_sim tool_press.launch mode:=lockstep    deterministic: steps to each pose stamp
       roslaunch mps_sim tool_press.launch pose_source:=tf   poses from /tf (plays probe_press_tf.bag)
       roslaunch mps_sim tool_press.launch play:=false use_sim_time:=false   your own pose publisher
       roslaunch mps_sim tool_press.launch rviz:=true

     The bag plays with rosbag's clock option after `delay` s: /clock comes from the bag, so with
     use_sim_time the node's time (and its stamps) follow the recording. In realtime mode a node
     slower than real time falls behind (status.lag) and catches up after the bag has ended. -->
<launch>
  <arg name="scene" default="$(find mps_sim)/config/scenes/tool_press_2d.yaml"/>
  <arg name="mode" default="realtime"/>            <!-- realtime | lockstep -->
  <arg name="pose_source" default="topic"/>        <!-- topic | tf -->
  <!-- probe_press_topic.bag (PoseStamped on /tools/probe/pose) or probe_press_tf.bag (/tf) -->
  <arg name="bag" default="$(find mps_sim)/data/trajectories/probe_press_$(arg pose_source).bag"/>
  <arg name="play" default="true"/>
  <arg name="rate" default="1.0"/>                 <!-- rosbag play rate -->
  <arg name="delay" default="2"/>                  <!-- s before the bag plays (node start-up) -->
  <arg name="rviz" default="false"/>
  <arg name="use_sim_time" default="true"/>
  <arg name="overrides" default="[]"/>             <!-- e.g. "['pressure.solver=cholmod']" -->
  <arg name="cloud_rate" default="20"/>            <!-- Hz (wall clock) of clouds/* -->

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="mps_sim" type="mps_sim_node" name="mps_sim" output="screen" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="pose_source" value="$(arg pose_source)"/>
    <param name="world_frame" value="world"/>
    <param name="cloud_rate" value="$(arg cloud_rate)"/>
    <rosparam param="overrides" subst_value="true">$(arg overrides)</rosparam>
  </node>

  <include if="$(arg play)" file="$(find mps_sim)/launch/play_trajectory.launch">
    <arg name="bag" value="$(arg bag)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="delay" value="$(arg delay)"/>
    <arg name="loop" value="false"/>
  </include>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(find mps_sim)/config/rviz/mps_sim.rviz"/>
</launch>
