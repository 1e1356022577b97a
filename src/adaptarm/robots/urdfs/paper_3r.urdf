<?xml version="1.0"?>
<!-- The 3-R planar arm of De la Sen & Almansa (2002), section 5, values (18), as a URDF.
     Point mass m1 = 4.6 kg at the end of link 1 (l1 = 0.5 m), m2 = 2.3 kg at the end of
     link 2 (l2 = 0.5 m); link 3 carries m3 = 1.0 kg at its proximal end (joint 3) and
     Izz = 0.1 kg m^2 about joint 3. Viscous and Coulomb friction 0.5 at every joint.
     The base joint turns the arm's plane (x, y) into the world's (x, z), so the standard
     gravity (0, 0, -9.81) acts along the arm's -y, as in the paper.
     Link 3's ixx = iyy = 0.05 are not in the paper: they make a valid rigid body and do
     not enter the planar dynamics. tests/test_urdf.py checks M, V, G against
     adaptarm.robots.paper to 1e-12. -->
<robot name="paper_3r">
  <link name="base"/>
  <link name="plane"/>
  <joint name="base_to_plane" type="fixed">
    <parent link="base"/>
    <child link="plane"/>
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
  </joint>
  <link name="link1">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="4.6"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="joint1" type="revolute">
    <parent link="plane"/>
    <child link="link1"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000" velocity="100"/>
    <dynamics damping="0.5" friction="0.5"/>
  </joint>
  <link name="link2">
    <inertial>
      <origin xyz="0.5 0 0" rpy="0 0 0"/>
      <mass value="2.3"/>
      <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/>
    </inertial>
  </link>
  <joint name="joint2" type="revolute">
    <parent link="link1"/>
    <child link="link2"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000" velocity="100"/>
    <dynamics damping="0.5" friction="0.5"/>
  </joint>
  <link name="link3">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="0.05" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.1"/>
    </inertial>
  </link>
  <joint name="joint3" type="revolute">
    <parent link="link2"/>
    <child link="link3"/>
    <origin xyz="0.5 0 0" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.14159" upper="3.14159" effort="1000" velocity="100"/>
    <dynamics damping="0.5" friction="0.5"/>
  </joint>
  <!-- The tool point: the paper arm's payload sits at l3 = 0.3 m along link 3 (the
       drawing length of adaptarm.robots.paper), as its parameter m_payload does. -->
  <link name="tool"/>
  <joint name="tool_joint" type="fixed">
    <parent link="link3"/>
    <child link="tool"/>
    <origin xyz="0.3 0 0" rpy="0 0 0"/>
  </joint>
</robot>
