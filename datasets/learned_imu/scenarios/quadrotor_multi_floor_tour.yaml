gauntlet: 1
name: quadrotor_multi_floor_tour
description: >
  Learned inertial odometry data (train): the quadrotor in multi_floor, the stair tour.
  The LiDAR-inertial odometry supplies the attitude and biases the network's
  input is corrected with, as on line.
seed: 1
seeds: 1
duration_s: 100
world: multi_floor
platform: quadrotor
route: tour
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
# The LiDAR-inertial odometry the shipped models were trained with: no
# vision, no engine selection.
estimators:
  - {name: so, type: super_odometry, params: {vision: false, engine_selection: false, learned_inertial: false}}
