<?xml version="1.0"?>
<robot name="env">
  <link name="a">
</robot
