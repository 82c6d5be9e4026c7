<?xml version="1.0"?>
<robot xmlns:xacro="http://www.ros.org/wiki/xacro" name="broken">
  <link name="base"><visual><geometry><box size="0.1 0.1 ${length}"/></geometry></visual></link>
</robot>
