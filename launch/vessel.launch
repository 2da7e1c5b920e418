<!-- The vessel scene (Fig. 10: a blood-filled elastic vessel between a support and a jaw) in
     mps_sim_node, the jaw driven by the shipped recorded trajectory (vessel_jaw_topic.bag or,
     with pose_source:=tf, vessel_jaw_tf.bag). Everything else as tool_press.launch:

       roslaunch mps_sim vessel.launch                       realtime (the node falls behind: see
                                                             status.lag and docs/performance.md)
       roslaunch mps_sim vessel.launch mode:=lockstep        steps to each pose stamp
       roslaunch mps_sim vessel.launch rviz:=true            clouds/elastic coloured by stress
       roslaunch mps_sim vessel.launch overrides:="['bodies[1].active=false']"   the empty vessel -->
<launch>
  <arg name="mode" default="realtime"/>
  <arg name="pose_source" default="topic"/>
  <arg name="play" default="true"/>
  <arg name="rate" default="1.0"/>
  <arg name="delay" default="2"/>
  <arg name="rviz" default="false"/>
  <arg name="use_sim_time" default="true"/>
  <arg name="overrides" default="[]"/>
  <arg name="cloud_rate" default="5"/>   <!-- Hz (wall clock); a 3D cloud set is about 0.6 MB -->
  <include file="$(find mps_sim)/launch/tool_press.launch">
    <arg name="scene" value="$(find mps_sim)/config/scenes/vessel.yaml"/>
    <arg name="bag" value="$(find mps_sim)/data/trajectories/vessel_jaw_$(arg pose_source).bag"/>
    <arg name="mode" value="$(arg mode)"/>
    <arg name="pose_source" value="$(arg pose_source)"/>
    <arg name="play" value="$(arg play)"/>
    <arg name="rate" value="$(arg rate)"/>
    <arg name="delay" value="$(arg delay)"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="use_sim_time" value="$(arg use_sim_time)"/>
    <arg name="overrides" value="$(arg overrides)"/>
    <arg name="cloud_rate" value="$(arg cloud_rate)"/>
  </include>
</launch>
