gauntlet: 1
name: ugv_open_field_figure8_slow
description: >
  Learned inertial odometry data (train): the ugv in open_field, figure-eights of 8 m lobes at 0.8 m/s.
  The LiDAR-inertial odometry supplies the attitude and biases the network's
  input is corrected with, as on line.
seed: 1
seeds: 1
duration_s: 60
world: open_field
platform: ugv
route: {type: figure8, center: [0, 0, 0], radius_m: 8, speed_mps: 0.8, laps: 2}
sensors:
  imu: {preset: mti630, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
# The LiDAR-inertial odometry the shipped models were trained with: no
# vision, no engine selection.
estimators:
  - {name: so, type: super_odometry, params: {vision: false, engine_selection: false, learned_inertial: false}}
