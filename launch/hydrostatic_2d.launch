<!-- The hydrostatic_2d scene in mps_sim_node, realtime (no tools). Args as scene.launch (rviz:=true, ...). -->
<launch>
  <arg name="rviz" default="false"/>
  <arg name="overrides" default="[]"/>
  <include file="$(find mps_sim)/launch/scene.launch">
    <arg name="scene" value="$(find mps_sim)/config/scenes/hydrostatic_2d.yaml"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="rviz_config" value="$(find mps_sim)/config/rviz/hydrostatic_2d.rviz"/>
    <arg name="overrides" value="$(arg overrides)"/>
  </include>
</launch>
