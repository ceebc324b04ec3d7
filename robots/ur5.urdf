<?xml version="1.0"?>
<!--
  A UR5-class 6-dof arm (Universal Robots UR5, CB3 geometry), written for toppath from the
  standard Denavit-Hartenberg table; no meshes, dynamics only.

  Sources of the figures (facts):
  - DH parameters, link masses and centres of mass: Universal Robots support article
    "DH parameters for calculations of kinematics and dynamics" (universal-robots.com/articles/
    ur/application-installation/dh-parameters-for-calculations-of-kinematics-and-dynamics/):
      d     = 0.089159, 0, 0, 0.10915, 0.09465, 0.0823 m
      a     = 0, -0.425, -0.39225, 0, 0, 0 m
      alpha = pi/2, 0, 0, pi/2, -pi/2, 0 rad
      mass  = 3.7, 8.393, 2.33, 1.219, 1.219, 0.1879 kg
      com (in DH frame i) = (0, -0.02561, 0.00193), (0.2125, 0, 0.11336), (0.15, 0, 0.0265),
                            (0, -0.0018, 0.01634), (0, 0.0018, 0.01634), (0, 0, -0.001159) m
  - Limits: UR5 technical specifications (+-360 deg range, 180 deg/s on every joint) and the
    rated joint torques of the UR joint sizes (150 N m for the three size-3 joints, 28 N m for
    the three size-1 wrist joints).
  - Inertias: UR publishes none. Each link is modelled as a uniform solid cylinder of its mass
    (radius r and length L given per link below, axis along the DH axis named there):
    I_axial = m r^2 / 2, I_transverse = m (3 r^2 + L^2) / 12 about the centre of mass.

  Frame convention: the URDF frame of link i is the DH frame i-1 rotated by theta_i about its z
  axis, so joint i rotates about z and the fixed part of DH row i-1,
  Tz(d) Tx(a) Rx(alpha), is the origin of joint i. The centre of mass and inertia of link i are
  therefore placed at (a_i, 0, d_i) + Rx(alpha_i) com_i with rpy = (alpha_i, 0, 0). The frame
  tool0 is DH frame 6 (the flange); base_link is DH frame 0.
  Units: m, rad, kg, kg m^2, N m, rad/s.
-->
<robot name="ur5_dh">

  <link name="base_link"/>

  <joint name="shoulder_pan_joint" type="revolute">
    <parent link="base_link"/>
    <child link="shoulder_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <!-- DH row 1; cylinder r = 0.06 m, L = 0.15 m along DH z. -->
  <link name="shoulder_link">
    <inertial>
      <origin xyz="0 -0.00193 0.063549" rpy="1.5707963267948966 0 0"/>
      <mass value="3.7"/>
      <inertia ixx="0.0102675" ixy="0" ixz="0" iyy="0.0102675" iyz="0" izz="0.00666"/>
    </inertial>
  </link>

  <joint name="shoulder_lift_joint" type="revolute">
    <parent link="shoulder_link"/>
    <child link="upper_arm_link"/>
    <origin xyz="0 0 0.089159" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="150"/>
  </joint>
  <!-- DH row 2; cylinder r = 0.06 m, L = 0.425 m along DH x. -->
  <link name="upper_arm_link">
    <inertial>
      <origin xyz="-0.2125 0 0.11336" rpy="0 0 0"/>
      <mass value="8.393"/>
      <inertia ixx="0.0151074" ixy="0" ixz="0" iyy="0.133885835417" iyz="0" izz="0.133885835417"/>
    </inertial>
  </link>

  <joint name="elbow_joint" type="revolute">
    <parent link="upper_arm_link"/>
    <child link="forearm_link"/>
    <origin xyz="-0.425 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.141592653589793" upper="3.141592653589793" velocity="3.141592653589793" effort="150"/>
  </joint>
  <!-- DH row 3; cylinder r = 0.05 m, L = 0.39225 m along DH x. -->
  <link name="forearm_link">
    <inertial>
      <origin xyz="-0.24225 0 0.0265" rpy="0 0 0"/>
      <mass value="2.33"/>
      <inertia ixx="0.0029125" ixy="0" ixz="0" iyy="0.031330745469" iyz="0" izz="0.031330745469"/>
    </inertial>
  </link>

  <joint name="wrist_1_joint" type="revolute">
    <parent link="forearm_link"/>
    <child link="wrist_1_link"/>
    <origin xyz="-0.39225 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <!-- DH row 4; cylinder r = 0.045 m, L = 0.12 m along DH z. -->
  <link name="wrist_1_link">
    <inertial>
      <origin xyz="0 -0.01634 0.10735" rpy="1.5707963267948966 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.00207991875" ixy="0" ixz="0" iyy="0.00207991875" iyz="0" izz="0.0012342375"/>
    </inertial>
  </link>

  <joint name="wrist_2_joint" type="revolute">
    <parent link="wrist_1_link"/>
    <child link="wrist_2_link"/>
    <origin xyz="0 0 0.10915" rpy="1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <!-- DH row 5; cylinder r = 0.045 m, L = 0.12 m along DH z. -->
  <link name="wrist_2_link">
    <inertial>
      <origin xyz="0 0.01634 0.09285" rpy="-1.5707963267948966 0 0"/>
      <mass value="1.219"/>
      <inertia ixx="0.00207991875" ixy="0" ixz="0" iyy="0.00207991875" iyz="0" izz="0.0012342375"/>
    </inertial>
  </link>

  <joint name="wrist_3_joint" type="revolute">
    <parent link="wrist_2_link"/>
    <child link="wrist_3_link"/>
    <origin xyz="0 0 0.09465" rpy="-1.5707963267948966 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-6.283185307179586" upper="6.283185307179586" velocity="3.141592653589793" effort="28"/>
  </joint>
  <!-- DH row 6; cylinder r = 0.0375 m, L = 0.0345 m along DH z. -->
  <link name="wrist_3_link">
    <inertial>
      <origin xyz="0 0 0.081141" rpy="0 0 0"/>
      <mass value="0.1879"/>
      <inertia ixx="8.4695925e-05" ixy="0" ixz="0" iyy="8.4695925e-05" iyz="0" izz="0.000132117187"/>
    </inertial>
  </link>

  <!-- DH frame 6 (tool flange). -->
  <joint name="tool0_joint" type="fixed">
    <parent link="wrist_3_link"/>
    <child link="tool0"/>
    <origin xyz="0 0 0.0823" rpy="0 0 0"/>
  </joint>
  <link name="tool0"/>

</robot>
