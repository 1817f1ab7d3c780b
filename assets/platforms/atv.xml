<!-- atv: a fast, heavy all-terrain vehicle (about 380 kg, up to 15 m/s),
     the learned inertial odometry's unseen domain. Car-like: the front
     wheels steer (Ackermann, one position actuator each), all four wheels
     are driven (velocity actuators), and every wheel hangs on a sprung,
     damped slide joint (35 kN/m, 3.5 kN s/m, ±0.12 m travel), so the body
     pitches under braking and rolls in turns as a real vehicle does. Wheels
     are spheres (smooth analytic contact). Body frame: x forward, y left,
     z up, origin at the chassis centre. Platform geoms use contype 2: they
     collide with the world (contype 1) but not with each other. -->
<mujoco model="atv">
  <asset>
    <material name="atv_body" rgba="0.2 0.35 0.15 1"/>
    <material name="atv_tire" rgba="0.08 0.08 0.08 1"/>
  </asset>
  <default>
    <default class="atv_suspension">
      <joint type="slide" axis="0 0 1" stiffness="35000" damping="3500" range="-0.12 0.12" limited="true"
             armature="1"/>
    </default>
    <default class="atv_tire">
      <geom type="sphere" size="0.33" mass="15" friction="1.2 0.02 0.001" material="atv_tire" contype="2"
            conaffinity="1"/>
    </default>
    <default class="atv_hub">
      <geom type="sphere" size="0.05" mass="5" contype="0" conaffinity="0" material="atv_body"/>
    </default>
  </default>
  <worldbody>
    <body name="base" pos="0 0 0.55">
      <freejoint name="base_free"/>
      <geom name="atv_chassis" type="box" size="1.0 0.5 0.2" mass="300" material="atv_body" contype="2" conaffinity="1"/>
      <site name="imu" pos="0 0 0" size="0.01"/>
      <site name="lidar0" pos="0.3 0 0.6" size="0.01"/>
      <site name="cam0" pos="1.0 0 0.2" size="0.01"/>
      <body name="atv_hub_front_left" pos="0.75 0.65 -0.22">
        <joint name="susp_front_left" class="atv_suspension"/>
        <geom name="atv_hub_front_left" class="atv_hub"/>
        <body name="atv_knuckle_front_left">
          <joint name="steer_front_left" type="hinge" axis="0 0 1" range="-0.6 0.6" limited="true" armature="0.5"/>
          <geom name="atv_knuckle_front_left" type="sphere" size="0.04" mass="2" contype="0" conaffinity="0" material="atv_body"/>
          <body name="atv_wheel_front_left">
            <joint name="wheel_front_left" type="hinge" axis="0 1 0" armature="0.2"/>
            <geom name="atv_wheel_front_left" class="atv_tire"/>
          </body>
        </body>
      </body>
      <body name="atv_hub_front_right" pos="0.75 -0.65 -0.22">
        <joint name="susp_front_right" class="atv_suspension"/>
        <geom name="atv_hub_front_right" class="atv_hub"/>
        <body name="atv_knuckle_front_right">
          <joint name="steer_front_right" type="hinge" axis="0 0 1" range="-0.6 0.6" limited="true" armature="0.5"/>
          <geom name="atv_knuckle_front_right" type="sphere" size="0.04" mass="2" contype="0" conaffinity="0" material="atv_body"/>
          <body name="atv_wheel_front_right">
            <joint name="wheel_front_right" type="hinge" axis="0 1 0" armature="0.2"/>
            <geom name="atv_wheel_front_right" class="atv_tire"/>
          </body>
        </body>
      </body>
      <body name="atv_hub_rear_left" pos="-0.75 0.65 -0.22">
        <joint name="susp_rear_left" class="atv_suspension"/>
        <geom name="atv_hub_rear_left" class="atv_hub"/>
        <body name="atv_wheel_rear_left">
          <joint name="wheel_rear_left" type="hinge" axis="0 1 0" armature="0.2"/>
          <geom name="atv_wheel_rear_left" class="atv_tire"/>
        </body>
      </body>
      <body name="atv_hub_rear_right" pos="-0.75 -0.65 -0.22">
        <joint name="susp_rear_right" class="atv_suspension"/>
        <geom name="atv_hub_rear_right" class="atv_hub"/>
        <body name="atv_wheel_rear_right">
          <joint name="wheel_rear_right" type="hinge" axis="0 1 0" armature="0.2"/>
          <geom name="atv_wheel_rear_right" class="atv_tire"/>
        </body>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="steer_front_left" joint="steer_front_left" kp="4000" ctrlrange="-0.6 0.6" forcerange="-800 800"/>
    <position name="steer_front_right" joint="steer_front_right" kp="4000" ctrlrange="-0.6 0.6" forcerange="-800 800"/>
    <velocity name="wheel_front_left" joint="wheel_front_left" kv="60" ctrlrange="-60 60" forcerange="-250 250"/>
    <velocity name="wheel_front_right" joint="wheel_front_right" kv="60" ctrlrange="-60 60" forcerange="-250 250"/>
    <velocity name="wheel_rear_left" joint="wheel_rear_left" kv="60" ctrlrange="-60 60" forcerange="-250 250"/>
    <velocity name="wheel_rear_right" joint="wheel_rear_right" kv="60" ctrlrange="-60 60" forcerange="-250 250"/>
  </actuator>
  <sensor>
    <gyro name="imu_gyro" site="imu"/>
    <accelerometer name="imu_accel" site="imu"/>
  </sensor>
</mujoco>
