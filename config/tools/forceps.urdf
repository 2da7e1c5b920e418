<?xml version="1.0"?>
<!-- Forceps: two flat jaws (4 x 12 x 30 mm) on a common base; each jaw is its own link, so each
     is a tool of its own with its own pose and wrench. Link frames are at the jaw tips. -->
<robot name="forceps">
  <link name="forceps_base"/>
  <link name="jaw_left">
    <collision>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.004 0.012 0.03"/></geometry>
    </collision>
  </link>
  <link name="jaw_right">
    <collision>
      <origin xyz="0 0 0.015" rpy="0 0 0"/>
      <geometry><box size="0.004 0.012 0.03"/></geometry>
    </collision>
  </link>
  <joint name="jaw_left_joint" type="prismatic">
    <parent link="forceps_base"/><child link="jaw_left"/>
    <origin xyz="-0.01 0 0" rpy="0 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.01" effort="10" velocity="0.1"/>
  </joint>
  <joint name="jaw_right_joint" type="prismatic">
    <parent link="forceps_base"/><child link="jaw_right"/>
    <origin xyz="0.01 0 0" rpy="0 0 0"/><axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.01" effort="10" velocity="0.1"/>
  </joint>
</robot>
