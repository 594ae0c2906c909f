<?xml version="1.0"?>
<robot name="env">

<link name="a"><collision><geometry><cylinder radius="nan" length="1"/></geometry></collision></link>
</robot>
