<!-- The rising bubble (section 4): mps_sim_node on bubble_2d (or bubble_3d), realtime, no tools.
     The node publishes the water and air on clouds/fluid (field `material`: 0 air, 1 water) and
     the bubble's events (screen_formed, bubble_burst, air_released, bubble_gone) on `events`
     (mps_sim/SimEvent).

       roslaunch mps_sim bubble.launch                            2D, with surface tension
       roslaunch mps_sim bubble.launch surface_tension:=false     the same without it (Fig. 6)
       roslaunch mps_sim bubble.launch dimension:=3 rviz:=true    the 3D bubble -->
<launch>
  <arg name="dimension" default="2"/>
  <arg name="surface_tension" default="true"/>
  <arg name="rviz" default="false"/>
  <arg name="st_off" value="['effects[2].active=false']"/>
  <include file="$(find mps_sim)/launch/scene.launch">
    <arg name="scene" value="$(find mps_sim)/config/scenes/bubble_$(arg dimension)d.yaml"/>
    <arg name="rviz" value="$(arg rviz)"/>
    <arg name="rviz_config" value="$(find mps_sim)/config/rviz/bubble_$(arg dimension)d.rviz"/>
    <arg if="$(arg surface_tension)" name="overrides" value="[]"/>
    <arg unless="$(arg surface_tension)" name="overrides" value="$(arg st_off)"/>
  </include>
</launch>
