<?xml version="1.0"?>
<robot name="milk">
  <link name="milk">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><mesh filename="meshes/milk.stl"/></geometry>
    </collision>
  </link>
</robot>
