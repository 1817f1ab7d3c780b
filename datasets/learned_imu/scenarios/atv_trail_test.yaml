gauntlet: 1
name: atv_trail_test
description: >
  Learned inertial odometry data of the unseen domain (test): the atv on the
  outdoor trail, held out: one lap of the 1.8 km stadium trail at 15 m/s
  (long straights and 100 m bends), another route and another IMU seed than
  the adaptation data. Never in the
  training dataset; the LiDAR-inertial odometry supplies attitude and biases.
seed: 2
seeds: 1
duration_s: 130
world: outdoor_trail
platform: atv
route: trail
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
# The LiDAR-inertial odometry the shipped models were trained with: no
# vision, no engine selection.
estimators:
  - {name: so, type: super_odometry, params: {vision: false, engine_selection: false, learned_inertial: false}}
