<?xml version="1.0"?>
<robot name="broken">
  <link name="base"/>
  <joint name="j" type="revolute">
    <parent link="base"/>
    <child link="missing_link"/>
    <limit lower="0" upper="1" velocity="1" effort="1"/>
  </joint>
</robot>
