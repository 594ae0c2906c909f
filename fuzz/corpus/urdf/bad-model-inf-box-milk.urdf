<?xml version="1.0"?>
<robot name="milk">
  <link name="milk">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="inf 0.095 0.2"/></geometry>
    </collision>
  </link>
</robot>
