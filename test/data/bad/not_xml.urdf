<robot name="broken">
  <link name="body">
</robot>
