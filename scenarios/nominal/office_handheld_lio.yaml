gauntlet: 1
name: office_handheld_lio
description: >
  The handheld carries a VLP-16 and an ADIS16448 once around the office's
  short loop (main corridor and open plan, through two doors): the
  LiDAR-inertial odometry on this platform's motion, in nominal conditions.
seed: 1
seeds: 2
duration_s: 60
world: office
platform: handheld
route: short_loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
estimators:
  - {name: so, type: super_odometry}
  - {name: dr, type: imu_dead_reckoning}
expect:
  # The issue's nominal figure, 0.3 % of the distance at the end point, and
  # an ATE bound of the same order (0.3 % of the ~45 m path is 0.14 m); the
  # LiDAR must beat dead reckoning with the same IMU at least tenfold (the
  # dead reckoner is metres off after 60 s, see ugv_office.yaml).
  - {metric: endpoint_drift_pct, estimator: so, max: 0.3}
  - {metric: ate_rmse_m, estimator: so, max: 0.15}
  - {metric: ate_rmse_m, estimator: so, max_ratio_to: dr, max: 0.1}
  - {metric: distance_m, estimator: so, min: 40.0}
