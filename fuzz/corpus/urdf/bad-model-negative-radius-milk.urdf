<?xml version="1.0"?>
<robot name="milk">
  <link name="milk">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="-0.04" length="0.09"/></geometry>
    </collision>
  </link>
</robot>
