gauntlet: 1
name: atv_figure8_test
description: >
  Learned inertial odometry data of the unseen domain (test): the atv on the
  outdoor trail at up to 15 m/s, held out: figure-eights of 30 m lobes at 12 m/s
  inside the trail, another route and another IMU seed. Never in the
  training dataset; the LiDAR-inertial odometry supplies attitude and biases.
seed: 2
seeds: 1
duration_s: 90
world: outdoor_trail
platform: atv
route: {type: figure8, center: [0, 0, 0], radius_m: 30, speed_mps: 12, laps: 3}
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
# The LiDAR-inertial odometry the shipped models were trained with: no
# vision, no engine selection.
estimators:
  - {name: so, type: super_odometry, params: {vision: false, engine_selection: false, learned_inertial: false}}
