<?xml version="1.0"?>
<!-- A small submarine for observa's URDF example (layouts/urdf/imu_dvl.toml).
     base_link is the body frame (FLU, REP-103); every sensor hangs from it
     through fixed joints.  rpy is fixed-axis roll, pitch, yaw in radians. -->
<robot name="sub">
  <link name="base_link"/>
  <link name="hull"/>
  <link name="electronics_tray"/>
  <link name="imu_link"/>
  <link name="dvl_link"/>
  <link name="depth_bow_link"/>
  <link name="depth_stern_link"/>
  <link name="depth_port_link"/>
  <link name="mast"/>
  <link name="mag_link"/>
  <link name="camera_link"/>

  <joint name="hull_joint" type="fixed">
    <parent link="base_link"/>
    <child link="hull"/>
    <origin xyz="0 0 -0.05" rpy="0 0 0"/>
  </joint>
  <!-- the tray sits a quarter turn about z -->
  <joint name="tray_joint" type="fixed">
    <parent link="hull"/>
    <child link="electronics_tray"/>
    <origin xyz="0.10 0.02 0.08" rpy="0 0 1.5707963267948966"/>
  </joint>
  <!-- the IMU board, on the tray, upside down (a half turn about x) -->
  <joint name="imu_joint" type="fixed">
    <parent link="electronics_tray"/>
    <child link="imu_link"/>
    <origin xyz="0.03 0 0.01" rpy="3.141592653589793 0 0"/>
  </joint>
  <!-- looking down, 45 degrees turned about z, under the hull -->
  <joint name="dvl_joint" type="fixed">
    <parent link="hull"/>
    <child link="dvl_link"/>
    <origin xyz="-0.15 0 -0.12" rpy="3.141592653589793 0 0.7853981633974483"/>
  </joint>
  <joint name="depth_bow_joint" type="fixed">
    <parent link="hull"/>
    <child link="depth_bow_link"/>
    <origin xyz="0.45 0.05 0.07"/>
  </joint>
  <joint name="depth_stern_joint" type="fixed">
    <parent link="hull"/>
    <child link="depth_stern_link"/>
    <origin xyz="-0.40 -0.06 0.03"/>
  </joint>
  <joint name="depth_port_joint" type="fixed">
    <parent link="hull"/>
    <child link="depth_port_link"/>
    <origin xyz="0.05 0.22 0.01"/>
  </joint>
  <joint name="mast_joint" type="fixed">
    <parent link="base_link"/>
    <child link="mast"/>
    <origin xyz="-0.02 -0.03 0.18" rpy="0 0 0"/>
  </joint>
  <!-- the magnetometer, tilted 10 degrees in pitch at the top of the mast -->
  <joint name="mag_joint" type="fixed">
    <parent link="mast"/>
    <child link="mag_link"/>
    <origin xyz="0 0 0.12" rpy="0 0.17453292519943295 0"/>
  </joint>
  <!-- a pan axis: the camera moves, so it has no fixed mounting pose -->
  <joint name="camera_pan" type="revolute">
    <parent link="mast"/>
    <child link="camera_link"/>
    <origin xyz="0.05 0 0.05"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.57" upper="1.57" effort="1" velocity="1"/>
  </joint>
</robot>
