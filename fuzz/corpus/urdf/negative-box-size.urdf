<?xml version="1.0"?>
<robot name="env">

<link name="a"><collision><geometry><box size="1 -1 0.1"/></geometry></collision></link>
</robot>
