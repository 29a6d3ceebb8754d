<?xml version="1.0"?>
<!-- A hanging arm for the path-actuator example: the upper arm is fixed (the root), the
     forearm hangs from the elbow (the origin) on a revolute joint about y; z is up. Sized for
     the cat-soleus muscle the example puts across the elbow. -->
<robot name="hanging_arm">
  <link name="upper_arm">
    <inertial>
      <origin xyz="0 0 0.1"/>
      <mass value="0.5"/>
      <inertia ixx="2e-3" ixy="0" ixz="0" iyy="2e-3" iyz="0" izz="1e-4"/>
    </inertial>
    <collision>
      <origin xyz="0 0 0.1"/>
      <geometry><cylinder radius="0.012" length="0.18"/></geometry>
    </collision>
  </link>
  <link name="forearm">
    <inertial>
      <origin xyz="0 0 -0.075"/>
      <mass value="0.1"/>
      <inertia ixx="2e-4" ixy="0" ixz="0" iyy="2e-4" iyz="0" izz="1e-5"/>
    </inertial>
    <collision>
      <origin xyz="0 0 -0.075"/>
      <geometry><cylinder radius="0.01" length="0.15"/></geometry>
    </collision>
  </link>
  <joint name="elbow" type="revolute">
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <parent link="upper_arm"/>
    <child link="forearm"/>
    <axis xyz="0 1 0"/>
    <limit lower="-2.6" upper="0.0" effort="100" velocity="20"/>
  </joint>
</robot>
