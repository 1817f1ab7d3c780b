# ctest: long
gauntlet: 1
name: long_corridor_fusion
description: >
  The corridor again, now with textured walls and a stereo camera: a wheeled
  robot with a VLP-16 and a 640x480 stereo pair (12 cm baseline, 10 Hz)
  drives the 320 m long_corridor_textured at 3 m/s. The geometry is the
  plain corridor's, so the LiDAR constrains nothing along the axis; the
  walls' texture does. The super_odometry must hand the forward axis to
  vision while the LiDAR keeps the others, and do far better than the
  LiDAR-inertial odometry without adaptation on the same data.
seed: 1
seeds: 5
duration_s: 112
world: long_corridor_textured
platform: ugv
route: {type: line, start: [1.5, 0, 0], heading_deg: 0, length_m: 317, speed_mps: 3}
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
  camera: {preset: stereo_640x480, rate_hz: 10}
estimators:
  - {name: so, type: super_odometry}
  - {name: lio, type: lio_no_adaptation}
expect:
  # In the corridor vision carries the forward axis: it brings 91-93 % of
  # the information along x (per seed, 5 seeds), the LiDAR the rest, from
  # the end walls far ahead; the LiDAR keeps the rotations (vision 9 % of
  # yaw) and the engine selection switches nothing off.
  - {metric: vision_weight_x, estimator: so, min: 0.8, window: {in_zone: corridor}}
  - {metric: lidar_weight_x, estimator: so, max: 0.2, window: {in_zone: corridor}}
  - {metric: vision_weight_yaw, estimator: so, max: 0.3, window: {in_zone: corridor}}
  - {metric: engine_on_fraction, estimator: so, engine: vision, min: 1}
  - {metric: engine_on_fraction, estimator: so, engine: lidar, min: 1}
  # The same data without adaptation: the registration slides along the
  # corridor (ATE 110-167 m over the seeds), the fusion holds 0.22 m, a
  # ratio of 0.0016.
  - {metric: ate_rmse_m, estimator: so, max_ratio_to: lio, max: 0.5}
  - {metric: ate_rmse_m, estimator: so, max: 0.4}
  - {metric: endpoint_drift_pct, estimator: so, max: 2.0, window: {in_zone: corridor}}
