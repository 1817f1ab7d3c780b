gauntlet: 1
name: quadrotor_corridor_stop_and_go
description: >
  Learned inertial odometry data (train): the quadrotor in long_corridor, stop-and-go along the corridor at 2 m/s, hovering 2 s every 20 m.
  The LiDAR-inertial odometry supplies the attitude and biases the network's
  input is corrected with, as on line.
seed: 1
seeds: 1
duration_s: 90
world: long_corridor
platform: quadrotor
route: {type: stop_and_go, start: [2, 0, 0], length_m: 300, speed_mps: 2.0, stop_every_m: 20, stop_s: 2}
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
# The LiDAR-inertial odometry the shipped models were trained with: no
# vision, no engine selection.
estimators:
  - {name: so, type: super_odometry, params: {vision: false, engine_selection: false, learned_inertial: false}}
