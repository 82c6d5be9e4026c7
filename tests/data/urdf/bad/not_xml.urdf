<robot name="broken">
  <link name="base">
  </lnk>
</robot>
