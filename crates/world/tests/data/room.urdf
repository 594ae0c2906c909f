<?xml version="1.0"?>
<!-- A test room: a table (top at 0.75 m) at x = 1 and a wall at x = -1. -->
<robot name="room">
  <link name="room_link"/>
  <link name="table">
    <collision><origin xyz="1.0 0 0.725"/><geometry><box size="0.6 1.0 0.05"/></geometry></collision>
    <collision><origin xyz="1.0 0 0.35"/><geometry><box size="0.1 0.1 0.7"/></geometry></collision>
  </link>
  <link name="wall">
    <collision><origin xyz="-1.0 0 1.0"/><geometry><box size="0.1 4.0 2.0"/></geometry></collision>
  </link>
  <joint name="table_joint" type="fixed"><parent link="room_link"/><child link="table"/></joint>
  <joint name="wall_joint" type="fixed"><parent link="room_link"/><child link="wall"/></joint>
</robot>
