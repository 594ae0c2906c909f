<?xml version="1.0"?>
<!-- A small test robot: a base box, a revolute arm with a mesh of each format, a gripper with a mimic finger. -->
<robot name="arm">
  <link name="base">
    <collision><origin xyz="0 0 0.1"/><geometry><box size="0.4 0.4 0.2"/></geometry></collision>
  </link>
  <link name="upper">
    <collision><origin xyz="0 0 0.25"/><geometry><cylinder radius="0.05" length="0.5"/></geometry></collision>
  </link>
  <link name="stl_link">
    <collision><geometry><mesh filename="package://testpkg/meshes/tetra.stl" scale="2 2 2"/></geometry></collision>
  </link>
  <link name="obj_link">
    <collision><geometry><mesh filename="meshes/tetra.obj"/></geometry></collision>
  </link>
  <link name="dae_link">
    <collision><geometry><mesh filename="meshes/tetra_yup_cm.dae"/></geometry></collision>
  </link>
  <link name="finger_a">
    <collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <link name="finger_b">
    <collision><origin xyz="0 0 0.05"/><geometry><sphere radius="0.02"/></geometry></collision>
  </link>
  <link name="tool"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/><origin xyz="0 0 0.2"/><axis xyz="0 1 0"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/>
  </joint>
  <joint name="stl_joint" type="fixed"><parent link="upper"/><child link="stl_link"/><origin xyz="0 0 0.5"/></joint>
  <joint name="obj_joint" type="fixed"><parent link="stl_link"/><child link="obj_link"/><origin xyz="0 0 0.1"/></joint>
  <joint name="dae_joint" type="fixed"><parent link="obj_link"/><child link="dae_link"/><origin xyz="0 0 0.1"/></joint>
  <joint name="finger_a_joint" type="prismatic">
    <parent link="dae_link"/><child link="finger_a"/><origin xyz="0 0.03 0.1"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/>
  </joint>
  <joint name="finger_b_joint" type="prismatic">
    <parent link="dae_link"/><child link="finger_b"/><origin xyz="0 -0.03 0.1"/><axis xyz="0 1 0"/>
    <limit lower="-0.04" upper="0" effort="1" velocity="1"/>
    <mimic joint="foo" multiplier="-1" offset="0"/>
  </joint>
  <joint name="tool_joint" type="fixed"><parent link="dae_link"/><child link="tool"/><origin xyz="0 0 0.15"/></joint>
</robot>
