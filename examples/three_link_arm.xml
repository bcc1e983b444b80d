<mujoco model="three_link_arm">
  <compiler angle="radian" autolimits="true"/>
  <option gravity="0 0 -9.81"/>
  <default>
    <joint damping="0.05" armature="0.01"/>
  </default>
  <worldbody>
    <body name="link1" pos="0 0 0.1">
      <joint name="shoulder_yaw" type="hinge" axis="0 0 1" range="-2.8 2.8"/>
      <inertial pos="0 0 0.15" mass="3.0" diaginertia="0.025 0.025 0.006"/>
      <body name="link2" pos="0 0 0.3">
        <joint name="shoulder_pitch" type="hinge" axis="0 1 0" range="-2.0 2.0"/>
        <inertial pos="0.2 0 0" mass="2.0" diaginertia="0.003 0.028 0.028"/>
        <body name="link3" pos="0.4 0 0">
          <joint name="elbow" type="hinge" axis="0 1 0" range="-2.5 2.5"/>
          <inertial pos="0.15 0 0" mass="1.0" quat="1 0 0 0" diaginertia="0.001 0.008 0.008"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <motor name="m1" joint="shoulder_yaw" ctrlrange="-60 60"/>
    <motor name="m2" joint="shoulder_pitch" ctrlrange="-60 60"/>
    <motor name="m3" joint="elbow" ctrlrange="-30 30"/>
  </actuator>
</mujoco>
