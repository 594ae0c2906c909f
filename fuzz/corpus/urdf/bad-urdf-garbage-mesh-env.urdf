<?xml version="1.0"?>
<robot name="env">

<link name="a"><collision><geometry><mesh filename="counter.stl"/></geometry></collision></link>
</robot>
