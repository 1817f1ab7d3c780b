# ctest: long
gauntlet: 1
name: dark_corridor
description: >
  Dark and degenerate at once: a wheeled robot with a VLP-16 and a 640x480
  stereo pair (12 cm baseline, 10 Hz) drives the 320 m long_corridor_textured
  at 1.5 m/s while the corridor's light is down to 3 % of nominal. The
  LiDAR constrains nothing along the axis; the camera's auto-exposure runs
  at its longest exposure and highest gain, so the frames are noisy and
  blurred. What vision still tracks must carry the forward axis: the drift
  over the corridor must stay within 3 % of the distance driven there, and
  below that of the same estimator without vision.
seed: 1
seeds: 5
duration_s: 212
world: long_corridor_textured
platform: ugv
route: {type: line, start: [1.5, 0, 0], heading_deg: 0, length_m: 317, speed_mps: 1.5}
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
  camera: {preset: stereo_640x480, rate_hz: 10}
estimators:
  - {name: so, type: super_odometry}
  - {name: lidar_only, type: super_odometry, params: {vision: false}}
degradations:
  # The corridor x 12..308 unlit to 3 %; the light returns over 2 m at its
  # ends, so the start and end areas stay lit.
  - {type: darkness, name: dark, from_s: 0, to_s: 212, region: box, center_m: [160, 0, 1.5], size_m: [296, 4, 4], level: 0.03, falloff_m: 2}
expect:
  - {metric: endpoint_drift_pct, estimator: so, max: 3.0, window: {in_zone: corridor}}
  - {metric: endpoint_drift_pct, estimator: so, max_ratio_to: lidar_only, max: 1.0, window: {in_zone: corridor}}
