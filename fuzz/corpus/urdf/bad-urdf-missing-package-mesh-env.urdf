<?xml version="1.0"?>
<robot name="env">

<link name="a"><collision><geometry><mesh filename="package://kitchen_description/meshes/sink.dae"/></geometry></collision></link>
</robot>
