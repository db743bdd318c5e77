<?xml version="1.0"?>
<!-- A 7-DOF arm on a mobile base, for examples/three_glasses_bin.ctask. The planar base
     itself is declared in the .ctask file; this file holds the arm. -->
<robot name="mm7">
  <link name="base_link">
    <collision><origin xyz="0 0 0.2" rpy="0 0 0"/><geometry><box size="0.6 0.6 0.4"/></geometry></collision>
  </link>
  <link name="link1">
    <collision><origin xyz="0 0 0.050" rpy="0 0 0"/><geometry><cylinder radius="0.06" length="0.1"/></geometry></collision>
  </link>
  <joint name="shoulder_pan" type="revolute">
    <origin xyz="0.2 0 0.4" rpy="0 0 0"/><parent link="base_link"/><child link="link1"/>
    <axis xyz="0 0 1"/><limit lower="-2.96" upper="2.96" effort="50" velocity="1.5"/>
  </joint>
  <link name="link2">
    <collision><origin xyz="0 0 0.175" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.35"/></geometry></collision>
  </link>
  <joint name="shoulder_lift" type="revolute">
    <origin xyz="0 0 0.1" rpy="0 0 0"/><parent link="link1"/><child link="link2"/>
    <axis xyz="0 1 0"/><limit lower="-1.8" upper="1.8" effort="50" velocity="1.5"/>
  </joint>
  <link name="link3">
    <collision><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><cylinder radius="0.05" length="0.05"/></geometry></collision>
  </link>
  <joint name="upper_roll" type="revolute">
    <origin xyz="0 0 0.35" rpy="0 0 0"/><parent link="link2"/><child link="link3"/>
    <axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" effort="50" velocity="1.5"/>
  </joint>
  <link name="link4">
    <collision><origin xyz="0 0 0.150" rpy="0 0 0"/><geometry><cylinder radius="0.045" length="0.3"/></geometry></collision>
  </link>
  <joint name="elbow" type="revolute">
    <origin xyz="0 0 0.05" rpy="0 0 0"/><parent link="link3"/><child link="link4"/>
    <axis xyz="0 1 0"/><limit lower="-2.3" upper="2.3" effort="50" velocity="1.5"/>
  </joint>
  <link name="link5">
    <collision><origin xyz="0 0 0.025" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.05"/></geometry></collision>
  </link>
  <joint name="forearm_roll" type="revolute">
    <origin xyz="0 0 0.3" rpy="0 0 0"/><parent link="link4"/><child link="link5"/>
    <axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" effort="50" velocity="1.5"/>
  </joint>
  <link name="link6">
    <collision><origin xyz="0 0 0.040" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.08"/></geometry></collision>
  </link>
  <joint name="wrist_pitch" type="revolute">
    <origin xyz="0 0 0.05" rpy="0 0 0"/><parent link="link5"/><child link="link6"/>
    <axis xyz="0 1 0"/><limit lower="-2.0" upper="2.0" effort="50" velocity="1.5"/>
  </joint>
  <link name="link7">
    <collision><origin xyz="0 0 0.020" rpy="0 0 0"/><geometry><cylinder radius="0.04" length="0.04"/></geometry></collision>
  </link>
  <joint name="wrist_roll" type="revolute">
    <origin xyz="0 0 0.08" rpy="0 0 0"/><parent link="link6"/><child link="link7"/>
    <axis xyz="0 0 1"/><limit lower="-2.9" upper="2.9" effort="50" velocity="1.5"/>
  </joint>
  <link name="tool"/>
  <joint name="tool_mount" type="fixed"><origin xyz="0 0 0.04" rpy="0 0 0"/><parent link="link7"/><child link="tool"/></joint>
</robot>
