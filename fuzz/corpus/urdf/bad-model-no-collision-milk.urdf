<?xml version="1.0"?>
<robot name="milk"><link name="milk"/></robot>
