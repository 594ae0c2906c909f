<?xml version="1.0"?>
<robot name="env">

<link name="a"><collision><geometry><mesh filename="counter.obj"/></geometry></collision></link>
</robot>
