<?xml version="1.0"?>
<!--
  CMU Direct-Drive Arm II (Volpe & Khosla force-control experiments), for forcelab.

  ASSUMED (sheet §2.2-§2.4): the kinematics and the inertias in this file are ENGINEERING
  ESTIMATES sized to the published facts (6 revolute joints, direct drive, ~1.25 m reach).
  The real DH table and identified inertial parameters are in Khosla, CMU-RI-TR-87-8
  (Table 1, Tables 2-4). They are kept in this one file so that the real values can replace them.

  Conventions: every link frame sits on its joint and is parallel to the base frame at q = 0;
  at q = 0 the arm points straight out along +x (tool tip at (1.254, 0, 0.60) m).
  Inertias are about the COM in the link frame (kg m^2), from sheet §2.4, with the rotor inertia
  J of sheet §2.3 folded into the CHILD link (direct drive: the rotor turns with the child link)
  as a thin disc: +J about the joint axis and +J/2 about the two transverse axes. Folding only
  J about the axis (J a a^T) would break the triangle inequality of links 2, 3 and 6, i.e. it
  is not a rigid body; a thin disc has the smallest transverse inertia a rotor can have.
  <dynamics damping friction> are the viscous (N m s/rad) and Coulomb (N m) friction of §2.3.
  Simulator-only settings (the compliant sensor joint, contact) live in scene files.
-->
<robot name="dd_arm_ii">
  <material name="pedestal_grey"><color rgba="0.35 0.35 0.38 1"/></material>
  <material name="motor_black"><color rgba="0.12 0.12 0.12 1"/></material>
  <material name="arm_orange"><color rgba="0.93 0.45 0.10 1"/></material>
  <material name="alu_silver"><color rgba="0.78 0.78 0.80 1"/></material>
  <material name="sensor_blue"><color rgba="0.20 0.35 0.75 1"/></material>
  <material name="steel"><color rgba="0.55 0.56 0.58 1"/></material>

  <!-- Pedestal, fixed to the world. ASSUMED (sheet §2.4): 200 kg, solid cylinder r 0.20 m,
       h 0.50 m below the joint-1 mounting face (z = 0). Its mass does not affect the dynamics. -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <mass value="200.0"/>
      <inertia ixx="6.1667" ixy="0" ixz="0" iyy="6.1667" iyz="0" izz="4.0"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.20" length="0.50"/></geometry>
      <material name="pedestal_grey"/>
    </visual>
    <collision>
      <origin xyz="0 0 -0.25" rpy="0 0 0"/>
      <geometry><cylinder radius="0.20" length="0.50"/></geometry>
    </collision>
  </link>

  <!-- Turret + joint-2 stator. ASSUMED (sheet §2.4): 45 kg, COM (0, 0, 0.45), solid cylinder
       r 0.18, h 0.40. Inertia: 0.965/0.965/0.729 (§2.4) + rotor J1 = 0.25 about z (§2.3). -->
  <link name="link1">
    <inertial>
      <origin xyz="0 0 0.45" rpy="0 0 0"/>
      <mass value="45.0"/>
      <inertia ixx="1.090" ixy="0" ixz="0" iyy="1.090" iyz="0" izz="0.979"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.12" length="0.25"/></geometry>
      <material name="motor_black"/>
    </visual>
    <visual>
      <origin xyz="0 0 0.45" rpy="0 0 0"/>
      <geometry><cylinder radius="0.18" length="0.40"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <collision>
      <origin xyz="0 0 0.45" rpy="0 0 0"/>
      <geometry><cylinder radius="0.18" length="0.40"/></geometry>
    </collision>
  </link>

  <!-- Upper arm + joint-3 stator. ASSUMED (sheet §2.4): 22 kg, COM (0.464, 0, 0); 10 kg box
       0.60x0.12x0.12 at x 0.30 + 12 kg motor disc r 0.12, t 0.12, axis y at x 0.60.
       Inertia: 0.082/0.889/0.861 (§2.4) + rotor J2 = 0.25 about y (§2.3). -->
  <link name="link2">
    <inertial>
      <origin xyz="0.464 0 0" rpy="0 0 0"/>
      <mass value="22.0"/>
      <inertia ixx="0.207" ixy="0" ixz="0" iyy="1.139" iyz="0" izz="0.986"/>
    </inertial>
    <visual>
      <origin xyz="0.30 0 0" rpy="0 0 0"/>
      <geometry><box size="0.60 0.12 0.12"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <visual>
      <!-- 4 mm longer than the link is wide, so that the motor's caps stand proud of the
           link's sides instead of sharing their plane (z-fighting stripes in renders). -->
      <origin xyz="0.60 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.12" length="0.124"/></geometry>
      <material name="motor_black"/>
    </visual>
    <collision>
      <origin xyz="0.30 0 0" rpy="0 0 0"/>
      <geometry><box size="0.60 0.12 0.12"/></geometry>
    </collision>
  </link>

  <!-- Elbow rotor + proximal forearm + joint-4 stator. ASSUMED (sheet §2.4): 10 kg, COM
       (0.090, 0, 0); 4 kg hub r 0.10 axis y at 0 + 6 kg cylinder r 0.08, h 0.15, axis x at
       x 0.15. Inertia: 0.0325/0.0949/0.0882 (§2.4) + rotor J3 = 0.05 about y (§2.3). -->
  <link name="link3">
    <inertial>
      <origin xyz="0.090 0 0" rpy="0 0 0"/>
      <mass value="10.0"/>
      <inertia ixx="0.0575" ixy="0" ixz="0" iyy="0.1449" iyz="0" izz="0.1132"/>
    </inertial>
    <visual>
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.10" length="0.10"/></geometry>
      <material name="motor_black"/>
    </visual>
    <visual>
      <origin xyz="0.15 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.08" length="0.15"/></geometry>
      <material name="arm_orange"/>
    </visual>
    <collision>
      <origin xyz="0.15 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.08" length="0.15"/></geometry>
    </collision>
  </link>

  <!-- Distal forearm + joint-5 stator. ASSUMED (sheet §2.4): 6 kg, COM (0.220, 0, 0); 2 kg tube
       r 0.05, h 0.20, axis x at x 0.10 + 4 kg motor r 0.07, t 0.08, axis y at x 0.28.
       Inertia: 0.0095/0.0609/0.0582 (§2.4) + rotor J4 = 0.005 about x (§2.3). -->
  <link name="link4">
    <inertial>
      <origin xyz="0.220 0 0" rpy="0 0 0"/>
      <mass value="6.0"/>
      <inertia ixx="0.0145" ixy="0" ixz="0" iyy="0.0634" iyz="0" izz="0.0607"/>
    </inertial>
    <visual>
      <origin xyz="0.10 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.05" length="0.20"/></geometry>
      <material name="alu_silver"/>
    </visual>
    <visual>
      <origin xyz="0.28 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.07" length="0.08"/></geometry>
      <material name="motor_black"/>
    </visual>
    <collision>
      <origin xyz="0.10 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.05" length="0.20"/></geometry>
    </collision>
  </link>

  <!-- Wrist body + joint-6 stator. ASSUMED (sheet §2.4): 3 kg, COM (0.040, 0, 0), cylinder
       r 0.06, h 0.08, axis x. Inertia: 0.0054/0.0043/0.0043 (§2.4) + rotor J5 = 0.005 about y. -->
  <link name="link5">
    <inertial>
      <origin xyz="0.040 0 0" rpy="0 0 0"/>
      <mass value="3.0"/>
      <inertia ixx="0.0079" ixy="0" ixz="0" iyy="0.0093" iyz="0" izz="0.0068"/>
    </inertial>
    <visual>
      <origin xyz="0.040 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.06" length="0.08"/></geometry>
      <material name="motor_black"/>
    </visual>
    <collision>
      <origin xyz="0.040 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.06" length="0.08"/></geometry>
    </collision>
  </link>

  <!-- Tool flange. ASSUMED (sheet §2.4): 0.5 kg, COM (0.090, 0, 0), disc r 0.05, t 0.02, axis x.
       Inertia: 0.00063/0.00033/0.00033 (§2.4) + rotor J6 = 0.002 about x (§2.3). -->
  <link name="link6">
    <inertial>
      <origin xyz="0.090 0 0" rpy="0 0 0"/>
      <mass value="0.5"/>
      <inertia ixx="0.00263" ixy="0" ixz="0" iyy="0.00133" iyz="0" izz="0.00133"/>
    </inertial>
    <visual>
      <origin xyz="0.090 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry>
      <material name="alu_silver"/>
    </visual>
    <collision>
      <origin xyz="0.090 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.05" length="0.02"/></geometry>
    </collision>
  </link>

  <!-- Lord 15/50 six-axis F/T sensor body (robot side of the strain gauges).
       ASSUMED (sheet §2.4, §2.6): 0.30 kg, cylinder r 0.0377, h 0.0333 (ATI Gamma size, S11),
       COM (0.0167, 0, 0). -->
  <link name="ft_sensor">
    <inertial>
      <origin xyz="0.0167 0 0" rpy="0 0 0"/>
      <mass value="0.30"/>
      <inertia ixx="0.00021" ixy="0" ixz="0" iyy="0.00013" iyz="0" izz="0.00013"/>
    </inertial>
    <visual>
      <origin xyz="0.01665 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.0377" length="0.0333"/></geometry>
      <material name="sensor_blue"/>
    </visual>
    <collision>
      <origin xyz="0.01665 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.0377" length="0.0333"/></geometry>
    </collision>
  </link>

  <!-- End effector beyond the strain gauges: 0.57 kg, 0.041 m long (published, Volpe & Khosla,
       sheet §2.1). ASSUMED (sheet §2.4): steel cylinder r 0.024, COM at mid-length.
       Its collision sphere (r 0.012, centred 0.012 short of the tip) is the only geometry meant
       to touch the environment; its lowest point in the tool direction is the tcp. -->
  <link name="end_effector">
    <inertial>
      <origin xyz="0.0205 0 0" rpy="0 0 0"/>
      <mass value="0.57"/>
      <inertia ixx="0.00016" ixy="0" ixz="0" iyy="0.00016" iyz="0" izz="0.00016"/>
    </inertial>
    <visual>
      <origin xyz="0.0205 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.024" length="0.041"/></geometry>
      <material name="steel"/>
    </visual>
    <collision>
      <origin xyz="0.029 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.012"/></geometry>
    </collision>
  </link>

  <!-- Tool centre point: a massless frame at the tool tip. -->
  <link name="tcp"/>

  <!-- Joints: origins and axes from the sheet's URDF-chain table (§2.2, ASSUMED layout);
       limits, peak efforts and velocities ASSUMED (§2.2); damping/friction ASSUMED (§2.3). -->
  <joint name="j1" type="revolute">
    <parent link="base_link"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.88" upper="2.88" effort="660" velocity="3.0"/>
    <dynamics damping="2.0" friction="8.0"/>
  </joint>

  <joint name="j2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0 0 0.60" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.57" upper="1.57" effort="660" velocity="3.0"/>
    <dynamics damping="2.0" friction="8.0"/>
  </joint>

  <joint name="j3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.60 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-2.62" upper="2.62" effort="200" velocity="5.0"/>
    <dynamics damping="1.0" friction="4.0"/>
  </joint>

  <joint name="j4" type="revolute">
    <parent link="link3"/>
    <child link="link4"/>
    <origin xyz="0.20 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14" upper="3.14" effort="50" velocity="8.0"/>
    <dynamics damping="0.1" friction="0.5"/>
  </joint>

  <joint name="j5" type="revolute">
    <parent link="link4"/>
    <child link="link5"/>
    <origin xyz="0.28 0 0" rpy="0 0 0"/>
    <axis xyz="0 -1 0"/>
    <limit lower="-1.92" upper="1.92" effort="50" velocity="8.0"/>
    <dynamics damping="0.1" friction="0.5"/>
  </joint>

  <joint name="j6" type="revolute">
    <parent link="link5"/>
    <child link="link6"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-3.14" upper="3.14" effort="15" velocity="8.0"/>
    <dynamics damping="0.05" friction="0.3"/>
  </joint>

  <!-- ASSUMED (sheet §2.2): wrist centre to sensor face 0.10 m. -->
  <joint name="ft_mount" type="fixed">
    <parent link="link6"/>
    <child link="ft_sensor"/>
    <origin xyz="0.10 0 0" rpy="0 0 0"/>
  </joint>

  <!-- The strain gauges: the scene turns THIS joint into the compliant sensor joint.
       0.0333 m = sensor height (derived from S11, sheet §2.2). -->
  <joint name="tool_mount" type="fixed">
    <parent link="ft_sensor"/>
    <child link="end_effector"/>
    <origin xyz="0.0333 0 0" rpy="0 0 0"/>
  </joint>

  <!-- End-effector length 0.041 m (published, sheet §2.1). -->
  <joint name="tcp" type="fixed">
    <parent link="end_effector"/>
    <child link="tcp"/>
    <origin xyz="0.041 0 0" rpy="0 0 0"/>
  </joint>
</robot>
