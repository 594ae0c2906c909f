<?xml version="1.0"?>
<!-- A workbench for a fixed-base arm (assets/scenes/panda_table.toml): a table
     0.7 x 1.0 m with its top at z 0.40, its near edge 0.3 m in front of the
     arm's base (the origin, facing +x). Primitives only. -->
<robot name="workbench">
  <link name="floor_origin"/>
  <link name="table_surface">
    <collision>
      <origin xyz="0.65 0.0 0.385" rpy="0 0 0"/>
      <geometry><box size="0.7 1.0 0.03"/></geometry>
    </collision>
  </link>
  <joint name="table_surface_joint" type="fixed">
    <parent link="floor_origin"/>
    <child link="table_surface"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
  <link name="table_legs">
    <collision>
      <origin xyz="0.34 0.46 0.185" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.37"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.34 -0.46 0.185" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.37"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.96 0.46 0.185" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.37"/></geometry>
    </collision>
    <collision>
      <origin xyz="0.96 -0.46 0.185" rpy="0 0 0"/>
      <geometry><box size="0.04 0.04 0.37"/></geometry>
    </collision>
  </link>
  <joint name="table_legs_joint" type="fixed">
    <parent link="floor_origin"/>
    <child link="table_legs"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
