gauntlet: 1
name: handheld_corridor_stop_and_go
description: >
  Learned inertial odometry data (train): the handheld in long_corridor, stop-and-go along the corridor at 1.4 m/s, a 2 s stop every 12 m.
  The LiDAR-inertial odometry supplies the attitude and biases the network's
  input is corrected with, as on line.
seed: 1
seeds: 1
duration_s: 90
world: long_corridor
platform: handheld
route: {type: stop_and_go, start: [2, 0, 0], length_m: 300, speed_mps: 1.4, stop_every_m: 12, stop_s: 2}
sensors:
  imu: {preset: mti630, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
# The LiDAR-inertial odometry the shipped models were trained with: no
# vision, no engine selection.
estimators:
  - {name: so, type: super_odometry, params: {vision: false, engine_selection: false, learned_inertial: false}}
