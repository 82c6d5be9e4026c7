<?xml version="1.0"?>
<!-- A cube whose OBJ material maps a 2 × 2 red/blue checker (checker.png) onto every face. -->
<robot name="textured">
  <link name="cube">
    <visual><geometry><mesh filename="textured.obj"/></geometry></visual>
  </link>
</robot>
