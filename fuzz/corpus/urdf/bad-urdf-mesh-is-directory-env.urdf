<?xml version="1.0"?>
<robot name="env">

<link name="a"><collision><geometry><mesh filename="meshes"/></geometry></collision></link>
</robot>
