<?xml version="1.0"?>
<!-- Checked: read back, at 8 seeded random configurations, its last frame by the URDF's rule, and M, G, C q̇ and τ from its frames and inertias (composite rigid bodies, Newton–Euler), equal the table's (largest relative difference 3.3e-15). -->
<!-- dhomega export of puma560 (PUMA 560 (Corke)), standard DH, 6 joints: link i moves with joint i;
     link0 is DH frame 0, link i is DH frame i - 1 turned (or slid) by joint i, and frame6 is DH frame 6.
     Lengths in metres. A joint the file gives no limits is continuous (revolute) or has a zero range (prismatic); effort and velocity are 0, unknown to a mechanism file.
     A joint's viscous and one-valued Coulomb friction are its <dynamics damping friction>.
     Left out, as a URDF holds no rotor inertia, one Coulomb friction per joint and numbers only: the rotor inertia (joints 1, 2, 3, 4, 5, 6), the Coulomb friction of a different value each way (joints 1, 2, 3, 4, 5, 6).
     Gravity [0, 0, -9.81] in link0's frame, as the file gives it (what URDF tools assume). -->
<robot name="PUMA 560 (Corke)">
  <link name="link0"/>
  <link name="link1">
    <inertial><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><mass value="0"/><inertia ixx="0" iyy="0.35" izz="0" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint1" type="continuous"><parent link="link0"/><child link="link1"/><axis xyz="0 0 1"/><dynamics damping="5.8018217679508"/></joint>
  <link name="link2">
    <inertial><origin xyz="0.068 0.006 0.2275" rpy="0 0 0"/><mass value="17.4"/><inertia ixx="0.13" iyy="0.524" izz="0.539" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint2" type="continuous"><parent link="link1"/><child link="link2"/><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><dynamics damping="9.496868641825"/></joint>
  <link name="link3">
    <inertial><origin xyz="0 0.07 0.16415" rpy="-1.5707963267948966 0 0"/><mass value="4.8"/><inertia ixx="0.066" iyy="0.086" izz="0.0125" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint3" type="continuous"><parent link="link2"/><child link="link3"/><origin xyz="0.4318 0 0" rpy="0 0 0"/><axis xyz="0 0 1"/><dynamics damping="3.9804259903722"/></joint>
  <link name="link4">
    <inertial><origin xyz="0 0 0.4508" rpy="1.5707963267948966 0 0"/><mass value="0.82"/><inertia ixx="0.0018" iyy="0.0013" izz="0.0018" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint4" type="continuous"><parent link="link3"/><child link="link4"/><origin xyz="0.0203 0 0.15005" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><dynamics damping="0.411645229697152"/></joint>
  <link name="link5">
    <inertial><origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><mass value="0.34"/><inertia ixx="0.0003" iyy="0.0004" izz="0.0003" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint5" type="continuous"><parent link="link4"/><child link="link5"/><origin xyz="0 0 0.4318" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/><dynamics damping="0.4272830209354"/></joint>
  <link name="link6">
    <inertial><origin xyz="0 0 0.032" rpy="0 0 0"/><mass value="0.09"/><inertia ixx="0.00015" iyy="0.00015" izz="0.00004" ixy="0" ixz="0" iyz="0"/></inertial>
  </link>
  <joint name="joint6" type="continuous"><parent link="link5"/><child link="link6"/><origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/><dynamics damping="0.2158232532732"/></joint>
  <link name="frame6"/>
  <joint name="frame6_fixed" type="fixed"><parent link="link6"/><child link="frame6"/><origin xyz="0 0 0" rpy="0 0 0"/></joint>
</robot>
