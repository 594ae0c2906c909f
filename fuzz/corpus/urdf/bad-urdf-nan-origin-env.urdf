<?xml version="1.0"?>
<robot name="env">

<link name="a"><collision><geometry><box size="1 1 0.1"/></geometry></collision></link>
<link name="b"><collision><geometry><box size="1 1 0.1"/></geometry></collision></link>
<joint name="j" type="fixed"><origin xyz="0 nan 0"/><parent link="a"/><child link="b"/></joint>
</robot>
