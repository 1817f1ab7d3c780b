gauntlet: 1
name: quadruped_open_field_figure8_slow
description: >
  Learned inertial odometry data (train): the quadruped in open_field, figure-eights of 6 m lobes at 0.6 m/s.
  The LiDAR-inertial odometry supplies the attitude and biases the network's
  input is corrected with, as on line.
seed: 1
seeds: 1
duration_s: 60
world: open_field
platform: quadruped
route: {type: figure8, center: [0, 0, 0], radius_m: 6, speed_mps: 0.6, laps: 2}
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
# The LiDAR-inertial odometry the shipped models were trained with: no
# vision, no engine selection.
estimators:
  - {name: so, type: super_odometry, params: {vision: false, engine_selection: false, learned_inertial: false}}
