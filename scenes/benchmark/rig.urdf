<?xml version="1.0"?>
<!-- The one-muscle benchmark rig: a fixed ground and a carriage on a prismatic joint along x,
     the muscle's line of action. The carriage frame is the muscle's insertion; its origin sits
     at the world origin at zero displacement, so the driven coordinate stays small and Rapier's
     f32 poses resolve it to about 1e-9 m. The muscle's origin is on the ground at x = -L0. -->
<robot name="benchmark_rig">
  <link name="ground">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="1.0"/>
      <inertia ixx="1e-3" ixy="0" ixz="0" iyy="1e-3" iyz="0" izz="1e-3"/>
    </inertial>
    <collision>
      <origin xyz="-0.09 0 0"/>
      <geometry><box size="0.01 0.04 0.04"/></geometry>
    </collision>
  </link>
  <link name="carriage">
    <inertial>
      <origin xyz="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/>
    </inertial>
    <collision>
      <origin xyz="0.005 0 0"/>
      <geometry><box size="0.01 0.02 0.02"/></geometry>
    </collision>
  </link>
  <joint name="slide" type="prismatic">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="ground"/>
    <child link="carriage"/>
    <axis xyz="1 0 0"/>
    <!-- wide enough for every benchmark trial: the force-length passive ramp reaches +66.6 mm -->
    <limit lower="-0.1" upper="0.1" effort="1000" velocity="1"/>
  </joint>
</robot>
