<?xml version="1.0"?>
<!-- Checked: read back, at 8 seeded random configurations, its last frame by the URDF's rule, and M, G, C q̇ and τ from its frames and inertias (composite rigid bodies, Newton–Euler), equal the table's (largest relative difference 3.9e-15). -->
<!-- dhomega export of franka-panda (Franka Emika Panda), modified DH, 7 joints: link i moves with joint i;
     link i is DH frame i.
     Lengths in metres. A joint the file gives no limits is continuous (revolute) or has a zero range (prismatic); effort and velocity are 0, unknown to a mechanism file.
     Gravity [0, 0, -9.81] in link0's frame, as the file gives it (what URDF tools assume). -->
<robot name="Franka Emika Panda">
  <link name="link0"/>
  <link name="link1">
    <inertial><origin xyz="0.003875 0.002081 0" rpy="0 0 0"/><mass value="4.970684"/><inertia ixx="0.70337" iyy="0.70661" izz="0.009117" ixy="-0.000139" ixz="0.006772" iyz="0.019169"/></inertial>
  </link>
  <joint name="joint1" type="continuous"><parent link="link0"/><child link="link1"/><origin xyz="0 0 0.333" rpy="0 0 0"/><axis xyz="0 0 1"/></joint>
  <link name="link2">
    <inertial><origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/><mass value="0.646926"/><inertia ixx="0.007962" iyy="0.02811" izz="0.025995" ixy="-0.003925" ixz="0.010254" iyz="0.000704"/></inertial>
  </link>
  <joint name="joint2" type="continuous"><parent link="link1"/><child link="link2"/><origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
  <link name="link3">
    <inertial><origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/><mass value="3.228604"/><inertia ixx="0.037242" iyy="0.036155" izz="0.01083" ixy="-0.004761" ixz="-0.011396" iyz="-0.012805"/></inertial>
  </link>
  <joint name="joint3" type="continuous"><parent link="link2"/><child link="link3"/><origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
  <link name="link4">
    <inertial><origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/><mass value="3.587895"/><inertia ixx="0.025853" iyy="0.019552" izz="0.028323" ixy="0.007796" ixz="-0.001332" iyz="0.008641"/></inertial>
  </link>
  <joint name="joint4" type="continuous"><parent link="link3"/><child link="link4"/><origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
  <link name="link5">
    <inertial><origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/><mass value="1.225946"/><inertia ixx="0.035549" iyy="0.029474" izz="0.008627" ixy="-0.002117" ixz="-0.004037" iyz="0.000229"/></inertial>
  </link>
  <joint name="joint5" type="continuous"><parent link="link4"/><child link="link5"/><origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
  <link name="link6">
    <inertial><origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/><mass value="1.666555"/><inertia ixx="0.001964" iyy="0.004354" izz="0.005433" ixy="0.000109" ixz="-0.001158" iyz="0.000341"/></inertial>
  </link>
  <joint name="joint6" type="continuous"><parent link="link5"/><child link="link6"/><origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
  <link name="link7">
    <inertial><origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/><mass value="0.735522"/><inertia ixx="0.012516" iyy="0.010027" izz="0.004815" ixy="-0.000428" ixz="-0.001196" iyz="-0.000741"/></inertial>
  </link>
  <joint name="joint7" type="continuous"><parent link="link6"/><child link="link7"/><origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/><axis xyz="0 0 1"/></joint>
</robot>
