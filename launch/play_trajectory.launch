<!-- Plays a recorded tool trajectory (PoseStamped on tools/<tool>/pose, or /tf) with /clock.

       roslaunch mps_sim play_trajectory.launch bag:=my.bag rate:=0.5 loop:=true

     A looping bag makes the stamps jump back at each start: mps_sim_node re-anchors its clock on
     such a jump (> 1 s back) and says so in status.last_warning. Set /use_sim_time (true) before
     the node starts when its time should follow the bag. -->
<launch>
  <arg name="bag" default="$(find mps_sim)/data/trajectories/probe_press_topic.bag"/>
  <arg name="rate" default="1.0"/>
  <arg name="loop" default="false"/>
  <arg name="delay" default="0"/>     <!-- s to wait after advertising, before playing -->

  <node if="$(arg loop)" pkg="rosbag" type="play" name="play_trajectory" output="screen"
        args="--clock -l -r $(arg rate) -d $(arg delay) $(arg bag)"/>
  <node unless="$(arg loop)" pkg="rosbag" type="play" name="play_trajectory" output="screen"
        args="--clock -r $(arg rate) -d $(arg delay) $(arg bag)"/>
</launch>
