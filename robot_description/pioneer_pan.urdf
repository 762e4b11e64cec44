<?xml version="1.0"?>
<!--
  A Pioneer-like differential-drive robot with a pan camera (the geometry of ViSP's vpPioneerPan).
    base_link        the middle of the drive-wheel axle, at ground level; x forward, z up.
    pan_joint        the pan head's vertical axis, 0.103 m ahead of the axle, 0.27 m up.
    camera_optical_frame
                     the camera, 0.065 m above the pan head on its axis; z optical axis, x right,
                     y down (OpenCV's axes); at pan = 0 it looks along x of the base.
    laser_frame      a 2-D laser at the front, 0.14 m ahead of the axle, 0.20 m up; x forward.
  Drive wheels: radius 0.0975 m, track 0.33 m. The chassis and the wheels have collision
  geometry (as drawn): the base's outline, 0.44 x 0.38 m from 0.25 m behind the axle.
-->
<robot name="pioneer_pan">
  <material name="red"><color rgba="0.75 0.10 0.10 1.0"/></material>
  <material name="black"><color rgba="0.10 0.10 0.10 1.0"/></material>
  <material name="grey"><color rgba="0.45 0.45 0.48 1.0"/></material>

  <link name="base_link">
    <visual>
      <origin xyz="-0.03 0 0.18" rpy="0 0 0"/>
      <geometry><box size="0.44 0.38 0.17"/></geometry>
      <material name="red"/>
    </visual>
    <collision>
      <origin xyz="-0.03 0 0.18" rpy="0 0 0"/>
      <geometry><box size="0.44 0.38 0.17"/></geometry>
    </collision>
    <inertial>
      <origin xyz="-0.03 0 0.18" rpy="0 0 0"/>
      <mass value="9.0"/>
      <inertia ixx="0.13" ixy="0" ixz="0" iyy="0.17" iyz="0" izz="0.25"/>
    </inertial>
  </link>

  <link name="left_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.04"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.04"/></geometry>
    </collision>
    <inertial><mass value="0.5"/><inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0024" iyz="0" izz="0.0012"/></inertial>
  </link>
  <joint name="left_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.165 0.0975" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="right_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.04"/></geometry>
      <material name="black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.0975" length="0.04"/></geometry>
    </collision>
    <inertial><mass value="0.5"/><inertia ixx="0.0012" ixy="0" ixz="0" iyy="0.0024" iyz="0" izz="0.0012"/></inertial>
  </link>
  <joint name="right_wheel_joint" type="continuous">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.165 0.0975" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
  </joint>

  <link name="pan_link">
    <visual>
      <origin xyz="0 0 0.03" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.06"/></geometry>
      <material name="grey"/>
    </visual>
    <inertial><mass value="0.3"/><inertia ixx="0.0001" ixy="0" ixz="0" iyy="0.0001" iyz="0" izz="0.0001"/></inertial>
  </link>
  <joint name="pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="pan_link"/>
    <origin xyz="0.103 0 0.27" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7" upper="1.7" effort="2" velocity="1.5"/>
  </joint>

  <link name="camera_optical_frame">
    <visual>
      <origin xyz="0 0 -0.01" rpy="0 0 0"/>
      <geometry><box size="0.06 0.03 0.03"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="camera_mount" type="fixed">
    <parent link="pan_link"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0 0 0.065" rpy="-1.5707963267948966 0 -1.5707963267948966"/>
  </joint>

  <link name="laser_frame">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.03" length="0.04"/></geometry>
      <material name="black"/>
    </visual>
  </link>
  <joint name="laser_mount" type="fixed">
    <parent link="base_link"/>
    <child link="laser_frame"/>
    <origin xyz="0.14 0 0.20" rpy="0 0 0"/>
  </joint>
</robot>
