<?xml version="1.0"?>
<robot name="bad">
  <link name="world"/>
  <link name="base_link"/>
  <link name="imu_link"/>
  <link name="pan_link"/>
  <link name="camera_link"/>
  <link name="bad_link"/>
  <joint name="world_joint" type="fixed">
    <parent link="world"/>
    <child link="base_link"/>
  </joint>
  <joint name="imu_joint" type="fixed">
    <parent link="base_link"/>
    <child link="imu_link"/>
    <origin xyz="0.1 0 0.2" rpy="0 0 1.5707963267948966"/>
  </joint>
  <joint name="pan" type="revolute">
    <parent link="base_link"/>
    <child link="pan_link"/>
    <axis xyz="0 0 1"/>
  </joint>
  <joint name="camera_joint" type="fixed">
    <parent link="pan_link"/>
    <child link="camera_link"/>
    <origin xyz="0.05 0 0"/>
  </joint>
  <joint name="bad_joint" type="fixed">
    <parent link="base_link"/>
    <child link="bad_link"/>
    <origin xyz="0.1 0.2" rpy="0 0 0"/>
  </joint>
</robot>
