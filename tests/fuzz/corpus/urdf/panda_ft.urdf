<?xml version="1.0"?>
<!--
  fitbench arm: Franka Emika Panda, 7-DOF, torque controlled, with a wrist F/T
  sensor and a tool.

  Kinematics: Franka Emika, "Robot and interface specifications" (Denavit-Hartenberg
  parameters in Craig's convention: d1 = 0.333, d3 = 0.316, a4 = 0.0825,
  a5 = -0.0825, d5 = 0.384, a7 = 0.088, d_flange = 0.107 m), written here as URDF
  joint origins as in franka_description. Joint position, velocity and torque limits
  from the same specification (q limits in rad; qd max 2.175 rad/s for joints 1-4,
  2.61 rad/s for joints 5-7; tau max 87 N m for joints 1-4, 12 N m for joints 5-7).

  Inertial parameters of links 1-7: C. Gaz, M. Cognetti, A. Oliva, P. Robuffo
  Giordano, A. De Luca, "Dynamic Identification of the Franka Emika Panda Robot With
  Retrieval of Feasible Parameters Using Penalty-Based Optimization", IEEE RA-L 4(4),
  2019, table of identified dynamic parameters (mass, centre of mass in the link
  frame, inertia about the centre of mass in the link frame).

  Wrist F/T sensor body: sized like an ATI Mini45 (Ø45 mm x 15.7 mm, 0.0917 kg,
  ATI Industrial Automation datasheet); modelled as a uniform cylinder. The sensor
  measuring frame is the origin of link "tool" (the sensor's tool-side face).
  Tool: a 0.35 kg aluminium peg holder, uniform cylinder Ø40 x 80 mm; its tool
  centre point frame "tool_tcp" lies 0.10 m along the tool z axis.
-->
<robot name="panda_ft">
  <!-- Fixed base: no inertial block (it does not enter the dynamics, and KDL
       cannot hold an inertia on the root link). -->
  <link name="panda_link0"/>

  <joint name="panda_joint1" type="revolute">
    <origin xyz="0 0 0.333" rpy="0 0 0"/>
    <parent link="panda_link0"/>
    <child link="panda_link1"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link1">
    <inertial>
      <origin xyz="0.003875 0.002081 -0.04762" rpy="0 0 0"/>
      <mass value="4.970684"/>
      <inertia ixx="0.70337" ixy="-0.000139" ixz="0.006772" iyy="0.70661" iyz="0.019169" izz="0.009117"/>
    </inertial>
  </link>

  <joint name="panda_joint2" type="revolute">
    <origin xyz="0 0 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="panda_link1"/>
    <child link="panda_link2"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.7628" upper="1.7628" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link2">
    <inertial>
      <origin xyz="-0.003141 -0.02872 0.003495" rpy="0 0 0"/>
      <mass value="0.646926"/>
      <inertia ixx="0.007962" ixy="-0.003925" ixz="0.010254" iyy="0.02811" iyz="0.000704" izz="0.025995"/>
    </inertial>
  </link>

  <joint name="panda_joint3" type="revolute">
    <origin xyz="0 -0.316 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link2"/>
    <child link="panda_link3"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link3">
    <inertial>
      <origin xyz="0.027518 0.039252 -0.066502" rpy="0 0 0"/>
      <mass value="3.228604"/>
      <inertia ixx="0.037242" ixy="-0.004761" ixz="-0.011396" iyy="0.036155" iyz="-0.012805" izz="0.01083"/>
    </inertial>
  </link>

  <joint name="panda_joint4" type="revolute">
    <origin xyz="0.0825 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link3"/>
    <child link="panda_link4"/>
    <axis xyz="0 0 1"/>
    <limit lower="-3.0718" upper="-0.0698" effort="87" velocity="2.175"/>
  </joint>
  <link name="panda_link4">
    <inertial>
      <origin xyz="-0.05317 0.104419 0.027454" rpy="0 0 0"/>
      <mass value="3.587895"/>
      <inertia ixx="0.025853" ixy="0.007796" ixz="-0.001332" iyy="0.019552" iyz="0.008641" izz="0.028323"/>
    </inertial>
  </link>

  <joint name="panda_joint5" type="revolute">
    <origin xyz="-0.0825 0.384 0" rpy="-1.5707963267948966 0 0"/>
    <parent link="panda_link4"/>
    <child link="panda_link5"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link5">
    <inertial>
      <origin xyz="-0.011953 0.041065 -0.038437" rpy="0 0 0"/>
      <mass value="1.225946"/>
      <inertia ixx="0.035549" ixy="-0.002117" ixz="-0.004037" iyy="0.029474" iyz="0.000229" izz="0.008627"/>
    </inertial>
  </link>

  <joint name="panda_joint6" type="revolute">
    <origin xyz="0 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link5"/>
    <child link="panda_link6"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.0175" upper="3.7525" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link6">
    <inertial>
      <origin xyz="0.060149 -0.014117 -0.010517" rpy="0 0 0"/>
      <mass value="1.666555"/>
      <inertia ixx="0.001964" ixy="0.000109" ixz="-0.001158" iyy="0.004354" iyz="0.000341" izz="0.005433"/>
    </inertial>
  </link>

  <joint name="panda_joint7" type="revolute">
    <origin xyz="0.088 0 0" rpy="1.5707963267948966 0 0"/>
    <parent link="panda_link6"/>
    <child link="panda_link7"/>
    <axis xyz="0 0 1"/>
    <limit lower="-2.8973" upper="2.8973" effort="12" velocity="2.61"/>
  </joint>
  <link name="panda_link7">
    <inertial>
      <origin xyz="0.010517 -0.004252 0.061597" rpy="0 0 0"/>
      <mass value="0.735522"/>
      <inertia ixx="0.012516" ixy="-0.000428" ixz="-0.001196" iyy="0.010027" iyz="-0.000741" izz="0.004815"/>
    </inertial>
  </link>

  <!-- Flange (ISO 9409-1-A50) 0.107 m along link 7's z axis. The F/T sensor body is
       bolted to it; the tool is bolted to the sensor's measuring face. -->
  <joint name="flange_to_ft_sensor" type="fixed">
    <origin xyz="0 0 0.107" rpy="0 0 0"/>
    <parent link="panda_link7"/>
    <child link="ft_sensor"/>
  </joint>
  <link name="ft_sensor">
    <!-- uniform cylinder r = 0.0225 m, h = 0.0157 m, m = 0.0917 kg -->
    <inertial>
      <origin xyz="0 0 0.00785" rpy="0 0 0"/>
      <mass value="0.0917"/>
      <inertia ixx="1.3489e-05" ixy="0" ixz="0" iyy="1.3489e-05" iyz="0" izz="2.3211e-05"/>
    </inertial>
  </link>

  <joint name="ft_sensor_to_tool" type="fixed">
    <origin xyz="0 0 0.0157" rpy="0 0 0"/>
    <parent link="ft_sensor"/>
    <child link="tool"/>
  </joint>
  <link name="tool">
    <!-- uniform cylinder r = 0.02 m, h = 0.08 m, m = 0.35 kg: I_xx = m(3r^2+h^2)/12 -->
    <inertial>
      <origin xyz="0 0 0.04" rpy="0 0 0"/>
      <mass value="0.35"/>
      <inertia ixx="0.00022167" ixy="0" ixz="0" iyy="0.00022167" iyz="0" izz="0.00007"/>
    </inertial>
  </link>

  <joint name="tool_to_tcp" type="fixed">
    <origin xyz="0 0 0.10" rpy="0 0 0"/>
    <parent link="tool"/>
    <child link="tool_tcp"/>
  </joint>
  <link name="tool_tcp"/>
</robot>
