gauntlet: 1
name: handheld_corridor_stop_and_go_test
description: >
  Learned inertial odometry data (test): the handheld in long_corridor, held out: stop-and-go at 1 m/s, a 3 s stop every 10 m.
  The LiDAR-inertial odometry supplies the attitude and biases the network's
  input is corrected with, as on line.
seed: 1
seeds: 1
duration_s: 120
world: long_corridor
platform: handheld
route: {type: stop_and_go, start: [2, 0, 0], length_m: 300, speed_mps: 1.0, stop_every_m: 10, stop_s: 3}
sensors:
  imu: {preset: d435i, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
# The LiDAR-inertial odometry the shipped models were trained with: no
# vision, no engine selection.
estimators:
  - {name: so, type: super_odometry, params: {vision: false, engine_selection: false, learned_inertial: false}}
