<?xml version="1.0"?>
<!--
  Chiu & Lee 1-DOF "jump impact" beam rig (USC / JPL), for forcelab.

  ASSUMED (sheet §3.2-§3.4): the hardware (beam size, hub, motor, gearhead) is an ENGINEERING
  ESTIMATE; the paper (Chiu & Lee, IEEE Control Systems Magazine 1997) was not available. All
  kinematic and inertial values are kept in this one file so real values can replace them.

  The beam swings in the horizontal plane about +z, so gravity puts no torque on the motor.
  Positive q moves the tip (+y at q = 0) toward the aluminium block, whose face is the plane
  y = 0 (block at y > 0 near x = 0.40). The tip pad touches the face at q = 0.
  Inertia budget about the pivot (sheet §3.3/§3.4): J_total = 4.00e-2 kg m^2
    = robot side m_r L^2 = J_total - m_s L^2 = 3.008e-2 (link "beam")
    + sensor side m_s L^2 = 0.062 * 0.40^2 = 0.992e-2 (link "tip").
  Simulator-only settings (the compliant gauge joint k_s = 2.8e4 N/m, contact) live in scene files.
-->
<robot name="beam_rig">
  <material name="motor_black"><color rgba="0.12 0.12 0.12 1"/></material>
  <material name="alu_silver"><color rgba="0.78 0.78 0.80 1"/></material>
  <material name="pad_red"><color rgba="0.80 0.15 0.12 1"/></material>
  <material name="block_alu"><color rgba="0.65 0.67 0.70 0.9"/></material>

  <!-- Motor housing, fixed to the world. ASSUMED (sheet §3.3): 1.5 kg cylinder r 0.04, h 0.10
       below the beam; its mass does not affect the dynamics. -->
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="1.85e-3" ixy="0" ixz="0" iyy="1.85e-3" iyz="0" izz="1.2e-3"/>
    </inertial>
    <visual>
      <origin xyz="0 0 -0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.04" length="0.10"/></geometry>
      <material name="motor_black"/>
    </visual>
  </link>

  <!-- Robot side of the beam: beam (less its tip mode mass) + hub + reflected rotor.
       ASSUMED (sheet §3.2/§3.4): mass 0.76 m_b = 0.132 kg (m_b = 0.174 kg, 6061 bar
       0.40 x 0.0254 x 0.00635 m; 0.24 m_b is the tip mode mass carried by "tip"), COM at
       x 0.15 m. Izz about the pivot = J_total - m_s L^2 = 3.008e-2, i.e. about the COM
       3.008e-2 - 0.132 * 0.15^2 = 2.711e-2 (it includes the reflected rotor
       J_m N^2 = 2.70e-2, sheet §3.3, and the hub 5.0e-4, sheet §3.2).
       ASSUMED: Ixx = Iyy = 1.36e-2, just enough for a physically valid tensor (Ixx + Iyy >= Izz);
       they do not enter the swing about z. -->
  <link name="beam">
    <inertial>
      <origin xyz="0.15 0 0" rpy="0 0 0"/>
      <mass value="0.132"/>
      <inertia ixx="1.36e-2" ixy="0" ixz="0" iyy="1.36e-2" iyz="0" izz="2.711e-2"/>
    </inertial>
    <visual>
      <origin xyz="0.19 0 0" rpy="0 0 0"/>
      <geometry><box size="0.38 0.0254 0.00635"/></geometry>
      <material name="alu_silver"/>
    </visual>
    <visual>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><cylinder radius="0.02" length="0.03"/></geometry>
      <material name="motor_black"/>
    </visual>
  </link>

  <!-- Sensor side / tip: m_s = 0.062 kg (sheet §3.4, derived: 0.24 m_b + 0.020 kg pad) at the
       contact radius. ASSUMED: pad inertia 1.0e-6 about its centre. The collision sphere
       (r 0.005, centred 0.005 short of the block face) is the only geometry that touches. -->
  <link name="tip">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.062"/>
      <inertia ixx="1.0e-6" ixy="0" ixz="0" iyy="1.0e-6" iyz="0" izz="1.0e-6"/>
    </inertial>
    <visual>
      <origin xyz="-0.01 0 0" rpy="0 0 0"/>
      <geometry><box size="0.02 0.0254 0.00635"/></geometry>
      <material name="alu_silver"/>
    </visual>
    <visual>
      <origin xyz="0 -0.005 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
      <material name="pad_red"/>
    </visual>
    <collision>
      <origin xyz="0 -0.005 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.005"/></geometry>
    </collision>
  </link>

  <!-- Aluminium target block, visual only (the compliant face is the scene's environment body).
       ASSUMED size 0.05 x 0.03 x 0.05 m, face at y = 0. -->
  <link name="block">
    <visual>
      <origin xyz="0.40 0.015 0" rpy="0 0 0"/>
      <geometry><box size="0.05 0.03 0.05"/></geometry>
      <material name="block_alu"/>
    </visual>
  </link>

  <!-- Motor + gearhead output. ASSUMED (sheet §3.3): peak torque 4.05 N m, speed command limit
       3 rad/s; range -2.0 .. +0.6 rad (the block stops the beam at q ~ 0). -->
  <joint name="beam_joint" type="revolute">
    <parent link="base_link"/>
    <child link="beam"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.0" upper="0.6" effort="4.05" velocity="3.0"/>
  </joint>

  <!-- The strain gauges: the scene turns THIS joint into the compliant sensor joint
       (k_s = 2.8e4 N/m along +y at the tip, sheet §3.2). L = 0.40 m is ASSUMED (sheet §3.2). -->
  <joint name="gauge" type="fixed">
    <parent link="beam"/>
    <child link="tip"/>
    <origin xyz="0.40 0 0" rpy="0 0 0"/>
  </joint>

  <joint name="block_mount" type="fixed">
    <parent link="base_link"/>
    <child link="block"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
  </joint>
</robot>
