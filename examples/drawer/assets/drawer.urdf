<?xml version="1.0"?>
<!-- A drawer for the built-in kitchen (assets/kitchen/kitchen.urdf), in the
     front of its sink cabinet (sink_area: x 1.24..1.83, the front face at
     x 1.24 facing the room, -x). Its joint's parent is the kitchen's
     sink_area link: the example adds these links and joints to the
     kitchen's before building the environment. Metres; the sink_area frame
     is the room's. -->
<robot name="sink_drawer">
  <!-- The drawer's frame: the centre of its front panel, closed. -->
  <link name="sink_drawer">
    <!-- front panel, 2 cm thick, flush with the cabinet front -->
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.50 0.16"/></geometry>
    </collision>
    <!-- the box behind it, inside the cabinet when closed -->
    <collision>
      <origin xyz="0.24 0 0" rpy="0 0 0"/>
      <geometry><box size="0.46 0.46 0.12"/></geometry>
    </collision>
  </link>
  <joint name="sink_drawer_joint" type="prismatic">
    <parent link="sink_area"/>
    <child link="sink_drawer"/>
    <origin xyz="1.23 0.50 0.72" rpy="0 0 0"/>
    <!-- opening pulls the drawer out of the cabinet, towards the room -->
    <axis xyz="-1 0 0"/>
    <limit lower="0" upper="0.40" effort="50" velocity="0.5"/>
  </joint>
  <!-- a horizontal bar handle, 3.5 cm in front of the panel -->
  <link name="sink_drawer_handle">
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.16 0.02"/></geometry>
    </collision>
  </link>
  <joint name="sink_drawer_handle_joint" type="fixed">
    <parent link="sink_drawer"/>
    <child link="sink_drawer_handle"/>
    <origin xyz="-0.045 0 0" rpy="0 0 0"/>
  </joint>
</robot>
