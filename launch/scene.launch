<!-- Runs any scene in mps_sim_node (realtime by default: the simulation keeps up with the wall
     clock as far as it can, sub-stepping; status.lag says how far it is behind).

       roslaunch mps_sim scene.launch scene:=$(rospack find mps_sim)/config/scenes/hydrostatic_2d.yaml -->
<launch>
  <arg name="scene"/>
  <arg name="mode" default="realtime"/>
  <arg name="pose_source" default="topic"/>
  <arg name="use_sim_time" default="false"/>
  <arg name="rviz" default="false"/>
  <arg name="rviz_config" default="$(find mps_sim)/config/rviz/mps_sim.rviz"/>   <!-- the view -->
  <arg name="overrides" default="[]"/>

  <param name="/use_sim_time" value="$(arg use_sim_time)"/>

  <node pkg="mps_sim" type="mps_sim_node" name="mps_sim" output="screen" required="true">
    <param name="scene" value="$(arg scene)"/>
    <param name="mode" value="$(arg mode)"/>
    <param name="pose_source" value="$(arg pose_source)"/>
    <rosparam param="overrides" subst_value="true">$(arg overrides)</rosparam>
  </node>

  <node if="$(arg rviz)" pkg="rviz" type="rviz" name="rviz"
        args="-d $(arg rviz_config)"/>
</launch>
