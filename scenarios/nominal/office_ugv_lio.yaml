# ctest: long
gauntlet: 1
name: office_ugv_lio
description: >
  A wheeled robot with a VLP-16 and an ADIS16448 drives two laps of the
  office loop, 340 m through the main corridor, the conference room, the
  textureless ring corridor and the open plan. The loop is 171 m long, so at
  1 m/s no place is seen again within 60 s. Nominal conditions: the
  LiDAR-inertial odometry must hold a fraction of a percent of drift, and
  the adaptive state direction must stay quiet.
seed: 1
seeds: 5
duration_s: 340
world: office
platform: ugv
route: loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
estimators:
  - {name: so, type: super_odometry}
expect:
  # Issue figures: median over 5 seeds of the end-point drift ≤ 0.3 % of
  # the distance and of the ATE (after SE(3) alignment, as evo computes it)
  # ≤ 0.25 m.
  - {metric: endpoint_drift_pct, estimator: so, max: 0.3}
  - {metric: ate_rmse_m, estimator: so, max: 0.25}
  - {metric: distance_m, estimator: so, min: 300.0}
  # At most 1 % of the scans flag an axis in the office (the issue's
  # figure; the noise-free reference flags none of them). Measured: 0.82 %
  # median, 0.4-1.7 % per seed, the forward axis in the long corridors.
  # Measured too: ATE 0.14-0.27 m (median 0.169), end-point drift
  # 0.05-0.16 % (median 0.101).
  - {metric: weak_fraction, estimator: so, max: 0.01}
