<?xml version="1.0"?>
<!-- A blunt surgical probe: a 6 mm shaft ending in a 10 mm ball. The link frame is at the tip. -->
<robot name="probe">
  <link name="probe_link">
    <collision>
      <origin xyz="0 0 0.005" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
    <collision>
      <origin xyz="0 0 0.045" rpy="0 0 0"/>
      <geometry><cylinder radius="0.003" length="0.08"/></geometry>
    </collision>
  </link>
</robot>
