<?xml version="1.0"?>
<robot name="env">

<link name="a"><collision><geometry><mesh filename="counter.stl" scale="1 0 1"/></geometry></collision></link>
</robot>
