<?xml version="1.0"?>
<robot name="broken">
  <link name="base_link"/>
  <link name="imu_link">
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
  </joint>
</robot>
