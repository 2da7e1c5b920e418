<!-- The spinnability scene (section 5, Fig. 7-9: a viscoelastic block between two grips pulled
     apart stretches into a thread, thins and breaks) in mps_sim_node, the grips driven by the
     shipped recorded trajectory (spinnability_grips_topic.bag or, with pose_source:=tf,
     spinnability_grips_tf.bag: 0.1 m/s apart for 1 s, as the scene's own keyframes). The break
     comes as the thread_broke event (its value: the stretch). Everything else as tool_press.launch:

       roslaunch mps_sim spinnability.launch                 lock-step (default: the 3D scene runs
                                                             far slower than real time)
       roslaunch mps_sim spinnability.launch mode:=realtime
       roslaunch mps_sim spinnability.launch overrides:="['effects[1].model=larson',
         'effects[1].alpha=~', 'effects[1].zeta=0.01', 'effects[1].modulus=20.0']"
       roslaunch mps_sim spinnability.launch overrides:="['spacing=0.0014']"   coarse, ~5x faster
       roslaunch mps_sim spinnability.launch rviz:=true -->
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
    <arg name="scene" value="$(find mps_sim)/config/scenes/spinnability.yaml"/>
    <arg name="bag" value="$(find mps_sim)/data/trajectories/spinnability_grips_$(arg pose_source).bag"/>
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
