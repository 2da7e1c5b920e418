<?xml version="1.0"?>
<!-- A plate for the spinnability scene: a flat square end plate (16 mm across, 3 mm thick) that
     the fluid block's end face rests on, as in a filament-stretching rheometer. Its face is at
     the link origin and looks towards +x; the right plate is the same link turned 180 degrees. -->
<robot name="plate">
  <link name="plate">
    <collision>  <!-- x in [-3, 0] mm -->
      <origin xyz="-0.0015 0 0" rpy="0 0 0"/>
      <geometry><box size="0.003 0.016 0.016"/></geometry>
    </collision>
  </link>
</robot>
