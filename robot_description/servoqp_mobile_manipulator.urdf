<?xml version="1.0"?>
<!--
  servoqp mobile manipulator: a differential-drive (unicycle) base, a 6-dof arm and a camera.
  Every geometric parameter is listed in README.md beside this file, with the element that holds it.

  Frames (docs/conventions.md):
    base_link            M, the middle of the drive-wheel axle, at ground level; x forward, z up.
    arm_joint_1          O0 = O1 = M + Dx x_M (at height 0.45 m); at q1 = 0 its frame is F0:
                         x0 = -y_M (right), y0 = x_M (forward), z0 up. x1 makes phi = q1 - pi/2 with x_M.
    arm_joint_5          O5, at d1 + d2 along x1 from O1 once the arm is planar; its axis is the
                         downward vertical in the planar configuration (planar_config.yaml).
    camera_optical_frame C = O5 + O6C; z_c optical axis (horizontal), y_c up, x_c = y_c x z_c (left).
    laser_frame          the 2-D laser range finder's scan plane, x forward.
-->
<robot name="servoqp_mobile_manipulator">

  <material name="base_grey"><color rgba="0.55 0.57 0.60 1.0"/></material>
  <material name="tyre_black"><color rgba="0.10 0.10 0.10 1.0"/></material>
  <material name="arm_orange"><color rgba="0.93 0.50 0.13 1.0"/></material>
  <material name="joint_dark"><color rgba="0.25 0.25 0.28 1.0"/></material>
  <material name="camera_blue"><color rgba="0.15 0.35 0.80 1.0"/></material>
  <material name="laser_yellow"><color rgba="0.95 0.85 0.15 1.0"/></material>

  <!-- ===================== Base: M at the origin of base_link ===================== -->
  <link name="base_link">
    <visual>
      <!-- chassis 0.60 x 0.46 x 0.25 m, from x = -0.20 to 0.40 m, from z = 0.10 to 0.35 m -->
      <origin xyz="0.10 0 0.225" rpy="0 0 0"/>
      <geometry><box size="0.60 0.46 0.25"/></geometry>
      <material name="base_grey"/>
    </visual>
    <collision>
      <!-- chassis 0.60 x 0.46 x 0.25 m, from x = -0.20 to 0.40 m, from z = 0.10 to 0.35 m -->
      <origin xyz="0.10 0 0.225" rpy="0 0 0"/>
      <geometry><box size="0.60 0.46 0.25"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.10 0 0.225" rpy="0 0 0"/>
      <mass value="40.0"/>
      <inertia ixx="0.91" ixy="0" ixz="0" iyy="1.41" iyz="0" izz="1.91"/>
    </inertial>
  </link>

  <!-- Drive wheels: radius 0.10 m, on the axle through M, track 0.52 m (y = +-0.26 m) -->
  <link name="left_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.10" length="0.05"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.10" length="0.05"/></geometry>
    </collision>
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.0027" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.0027"/>
    </inertial>
  </link>
  <joint name="left_wheel_mount" type="fixed">
    <parent link="base_link"/>
    <child link="left_wheel"/>
    <origin xyz="0 0.26 0.10" rpy="0 0 0"/>
  </joint>

  <link name="right_wheel">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.10" length="0.05"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.10" length="0.05"/></geometry>
    </collision>
    <inertial>
      <mass value="1.0"/>
      <inertia ixx="0.0027" ixy="0" ixz="0" iyy="0.005" iyz="0" izz="0.0027"/>
    </inertial>
  </link>
  <joint name="right_wheel_mount" type="fixed">
    <parent link="base_link"/>
    <child link="right_wheel"/>
    <origin xyz="0 -0.26 0.10" rpy="0 0 0"/>
  </joint>

  <!-- Rear caster: sphere of radius 0.05 m at x = -0.15 m -->
  <link name="caster">
    <visual>
      <geometry><sphere radius="0.05"/></geometry>
      <material name="tyre_black"/>
    </visual>
    <collision>
      <geometry><sphere radius="0.05"/></geometry>
    </collision>
    <inertial>
      <mass value="0.3"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="caster_mount" type="fixed">
    <parent link="base_link"/>
    <child link="caster"/>
    <origin xyz="-0.15 0 0.05" rpy="0 0 0"/>
  </joint>

  <!-- Laser range finder: on the front face of the chassis, scan plane at x = 0.42 m, z = 0.25 m,
       facing forward. Obstacles lower than the arm (0.45 m) but taller than 0.25 m are seen by the
       laser and pass under the arm, as the paper assumes ("obstacles smaller than the target"). -->
  <link name="laser_frame">
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.06"/></geometry>
      <material name="laser_yellow"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.035" length="0.06"/></geometry>
    </collision>
    <inertial>
      <mass value="0.4"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0002" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="laser_mount" type="fixed">
    <parent link="base_link"/>
    <child link="laser_frame"/>
    <origin xyz="0.42 0 0.25" rpy="0 0 0"/>
  </joint>

  <!-- ===================== Arm: 6 revolute joints ===================== -->
  <!-- Joint 1: vertical axis at O0 = M + Dx x_M, Dx = 0.30 m; rpy yaw -pi/2 makes x0 = -y_M. -->
  <link name="arm_link_1">
    <visual>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.10"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <geometry><cylinder radius="0.07" length="0.10"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.004" ixy="0" ixz="0" iyy="0.004" iyz="0" izz="0.005"/>
    </inertial>
  </link>
  <joint name="arm_joint_1" type="revolute">
    <parent link="base_link"/>
    <child link="arm_link_1"/>
    <origin xyz="0.30 0 0.35" rpy="0 0 -1.5707963267948966"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.3962634015954636" upper="4.537856055185257" effort="60" velocity="2.0"/>
  </joint>

  <!-- Joint 2: shoulder pitch, 0.10 m above O1; upper arm d1 = 0.45 m along x -->
  <link name="arm_link_2">
    <visual>
      <origin xyz="0.225 0 0" rpy="0 0 0"/>
      <geometry><box size="0.45 0.08 0.08"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <collision>
      <origin xyz="0.225 0 0" rpy="0 0 0"/>
      <geometry><box size="0.45 0.08 0.08"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.225 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.003" ixy="0" ixz="0" iyy="0.052" iyz="0" izz="0.052"/>
    </inertial>
  </link>
  <joint name="arm_joint_2" type="revolute">
    <parent link="arm_link_1"/>
    <child link="arm_link_2"/>
    <origin xyz="0 0 0.10" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="80" velocity="1.5"/>
  </joint>

  <!-- Joint 3: elbow pitch at d1 = 0.45 m; forearm to the wrist roll 0.30 m -->
  <link name="arm_link_3">
    <visual>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><box size="0.30 0.07 0.07"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <geometry><box size="0.30 0.07 0.07"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="2.0"/>
      <inertia ixx="0.0016" ixy="0" ixz="0" iyy="0.016" iyz="0" izz="0.016"/>
    </inertial>
  </link>
  <joint name="arm_joint_3" type="revolute">
    <parent link="arm_link_2"/>
    <child link="arm_link_3"/>
    <origin xyz="0.45 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="40" velocity="2.0"/>
  </joint>

  <!-- Joint 4: wrist roll about the forearm axis; locked at -pi/2, it turns the joint-5 axis down -->
  <link name="arm_link_4">
    <visual>
      <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.10"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0.05 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.035" length="0.10"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.05 0 0" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0009" iyz="0" izz="0.0009"/>
    </inertial>
  </link>
  <joint name="arm_joint_4" type="revolute">
    <parent link="arm_link_3"/>
    <child link="arm_link_4"/>
    <origin xyz="0.30 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="20" velocity="3.0"/>
  </joint>

  <!-- Joint 5: wrist pitch about y4, 0.10 m further (d2 = 0.30 + 0.10 = 0.40 m from the elbow) -->
  <link name="arm_link_5">
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.09"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
      <geometry><cylinder radius="0.04" length="0.09"/></geometry>
    </collision>
    <inertial>
      <mass value="0.5"/>
      <inertia ixx="0.0003" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="arm_joint_5" type="revolute">
    <parent link="arm_link_4"/>
    <child link="arm_link_5"/>
    <origin xyz="0.10 0 0" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.0" upper="2.0" effort="15" velocity="2.0"/>
  </joint>

  <!-- Joint 6: flange roll about x5, at O5 (O6 = O5: spherical wrist) -->
  <link name="arm_link_6">
    <visual>
      <origin xyz="0.04 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.08"/></geometry>
      <material name="joint_dark"/>
    </visual>
    <collision>
      <origin xyz="0.04 0 0" rpy="0 1.5707963267948966 0"/>
      <geometry><cylinder radius="0.03" length="0.08"/></geometry>
    </collision>
    <visual>
      <!-- camera body around the optical centre -->
      <origin xyz="0.10 -0.05 0.04" rpy="0 0 0"/>
      <geometry><box size="0.06 0.05 0.07"/></geometry>
      <material name="camera_blue"/>
    </visual>
    <collision>
      <!-- camera body around the optical centre -->
      <origin xyz="0.10 -0.05 0.04" rpy="0 0 0"/>
      <geometry><box size="0.06 0.05 0.07"/></geometry>
    </collision>
    <inertial>
      <origin xyz="0.06 0 0" rpy="0 0 0"/>
      <mass value="0.4"/>
      <inertia ixx="0.0002" ixy="0" ixz="0" iyy="0.0003" iyz="0" izz="0.0003"/>
    </inertial>
  </link>
  <joint name="arm_joint_6" type="revolute">
    <parent link="arm_link_5"/>
    <child link="arm_link_6"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14159" upper="3.14159" effort="10" velocity="3.0"/>
  </joint>

  <!-- Camera optical centre C: O6C = (0.12, -0.05, 0.04) m in arm_link_6
       (0.12 m along the optical axis, 0.05 m up, 0.04 m to the left in the planar configuration).
       rpy (pi, -pi/2, 0): z_c = x6, y_c = -y6 (up), x_c = z6 (left). -->
  <link name="camera_optical_frame"/>
  <joint name="camera_mount" type="fixed">
    <parent link="arm_link_6"/>
    <child link="camera_optical_frame"/>
    <origin xyz="0.12 -0.05 0.04" rpy="3.141592653589793 -1.5707963267948966 0"/>
  </joint>
</robot>
