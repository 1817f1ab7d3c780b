gauntlet: 1
name: inertial_only_handheld
description: >
  A person carrying a handheld rig with only its IMU for 60 s on a held-out route (stop-and-go
  along the long corridor at 1 m/s, a 3 s stop every 10 m; the route of the
  learned-IMU dataset's test split): the learned inertial odometry against
  dead reckoning, both from the same initial state, as when every
  exteroceptive sensor is lost.
seed: 11
seeds: 5
duration_s: 60
world: long_corridor
platform: handheld
route: {type: stop_and_go, start: [2, 0, 0], length_m: 300, speed_mps: 1.0, stop_every_m: 10, stop_s: 3}
sensors:
  imu: {preset: d435i, rate_hz: 200}
estimators:
  - {name: learned, type: learned_imu}
  - {name: dr, type: imu_dead_reckoning}
expect:
  # The issue's figures: the end-point error within 3 % of the distance
  # walked, and the ATE at least five times lower than dead reckoning with
  # the same IMU (medians over the seeds).
  - {metric: endpoint_drift_pct, estimator: learned, max: 3.0}
  - {metric: ate_origin_rmse_m, estimator: learned, max_ratio_to: dr, max: 0.2}
  - {metric: distance_m, estimator: learned, min: 30.0}
