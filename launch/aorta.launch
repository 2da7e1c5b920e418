<!-- The aorta scene (section 6, Fig. 11: an aorta from image data, blood flowing in at the top and
     out at the bottom, two tools deforming the wall, a timed cut bleeding) in mps_sim_node, the
     two tools driven by the shipped recorded trajectory (aorta_tools_topic.bag or, with
     pose_source:=tf, aorta_tools_tf.bag: push 0-0.15 s and hold to 0.3 s, as the scene's own
     keyframes). The cut at t = 0.1 s is the scene's; bleeding comes on `bleeding`
     (mps_sim/BleedingEvent) and `status.leaked_volume`. Everything else as tool_press.launch:

       roslaunch mps_sim aorta.launch                        lock-step (default: the 3D scene runs
                                                             far slower than real time)
       roslaunch mps_sim aorta.launch mode:=realtime
       roslaunch mps_sim aorta.launch overrides:="['effects[1].cuts=[]']"   no cut
       roslaunch mps_sim aorta.launch rviz:=true -->
<launch>
  <arg name="mode" default="lockstep"/>
  <arg name="pose_source" default="topic"/>
  <arg name="play" default="true"/>
  <arg name="rate" default="1.0"/>
  <arg name="delay" default="2"/>
  <arg name="rviz" default="false"/>
  <arg name="use_sim_time" default="true"/>
  <arg name="overrides" default="[]"/>
  <arg name="cloud_rate" default="5"/>   <!-- Hz (wall clock) -->
  <include file="$(find mps_sim)/launch/tool_press.launch">
    <arg name="scene" value="$(find mps_sim)/config/scenes/aorta.yaml"/>
    <arg name="bag" value="$(find mps_sim)/data/trajectories/aorta_tools_$(arg pose_source).bag"/>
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
