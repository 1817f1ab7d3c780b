gauntlet: 1
name: open_field_ugv_lio
description: >
  A wheeled robot with a VLP-16 and an ADIS16448 drives the open field's
  60 m x 40 m loop at 2.5 m/s. The ground is flat and bare; what holds x, y
  and yaw are trees, a shed, rocks and poles 10-70 m away, which the
  VLP-16's 2-degree beams sample in strips 0.35-2.4 m apart. Lines and
  tilted planes fitted to those strips move with the viewpoint and tilt
  the estimate scan after scan; with far_horizontal_range_m a far point is
  matched only to features that hold it in the sensor's horizontal plane
  (upright planes, lines along the sensor's z), and the odometry holds.
seed: 1
seeds: 3
duration_s: 60
world: open_field
platform: ugv
route: loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
estimators:
  # 25 m: where one beam's strip fills a 1 m map voxel (1 m / 2° = 29 m).
  - {name: far, type: super_odometry, params: {far_horizontal_range_m: 25}}
  - {name: default, type: super_odometry}
expect:
  # Measured per seed: ATE 0.37, 3.10 and 0.34 m with the rule, 20.6, 19.4
  # and 41.5 m without (the tilt reaches 30 mrad in 25 s and gravity leaks
  # into the horizontal); flagged updates 6, 70 and 36 % with it, 67-73 %
  # without, where the noise-free reference flags none.
  - {metric: ate_rmse_m, estimator: far, max: 1.0}
  - {metric: ate_rmse_m, estimator: far, max_ratio_to: default, max: 0.1}
  - {metric: weak_fraction, estimator: far, max: 0.5}
  - {metric: distance_m, estimator: far, min: 100.0}
