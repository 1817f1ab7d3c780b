gauntlet: 1
name: ugv_corridor_stop_and_go_fast
description: >
  Learned inertial odometry data (train): the ugv in long_corridor, stop-and-go along the corridor at 1.6 m/s, a 3 s stop every 10 m.
  The LiDAR-inertial odometry supplies the attitude and biases the network's
  input is corrected with, as on line.
seed: 1
seeds: 1
duration_s: 90
world: long_corridor
platform: ugv
route: {type: stop_and_go, start: [2, 0, 0], length_m: 300, speed_mps: 1.6, stop_every_m: 10, stop_s: 3}
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
# The LiDAR-inertial odometry the shipped models were trained with: no
# vision, no engine selection.
estimators:
  - {name: so, type: super_odometry, params: {vision: false, engine_selection: false, learned_inertial: false}}
