gauntlet: 1
name: atv_trail_adapt
description: >
  Learned inertial odometry data of the unseen domain (train): the atv on the
  outdoor trail at up to 15 m/s, adapt on line: the first 60 s of the trail. Never in the
  training dataset; the LiDAR-inertial odometry supplies attitude and biases.
seed: 1
seeds: 1
duration_s: 60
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
