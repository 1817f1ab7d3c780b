gauntlet: 1
name: lidar_cardboard_ugv
description: >
  After the cardboard experiment of Super Odometry: a wheeled robot drives
  the office's short loop while its OS1-64 is covered, first on the left
  side, then in front and behind, then completely, then uncovered again. A
  cover held close (0.2 m, inside the 0.5 m minimum range) leaves its
  sector without returns; one held at 0.8 m returns from the cover itself.
seed: 1
seeds: 2
duration_s: 48
world: office
platform: ugv
route: short_loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: os1_64, rate_hz: 10}
estimators:
  - {name: dr, type: imu_dead_reckoning}
degradations:
  - {type: lidar_mask, name: left, from_s: 8, to_s: 16, az_from_deg: 45, az_to_deg: 135, range_m: 0.2}
  - {type: lidar_mask, name: front, from_s: 16, to_s: 24, az_from_deg: -45, az_to_deg: 45, range_m: 0.2}
  - {type: lidar_mask, name: back, from_s: 16, to_s: 24, az_from_deg: 135, az_to_deg: -135, range_m: 0.2}
  - {type: lidar_blackout, name: blocked, from_s: 24, to_s: 30}
  - {type: lidar_mask, name: held_off, from_s: 30, to_s: 38, az_from_deg: 45, az_to_deg: 135, range_m: 0.8}
expect:
  # The columns of an OS1-64 lie at azimuths 180° - 360° c/1024: a 90°
  # sector holds 257 of the 1024 columns (both ends on a column), so a
  # cover hides 257/1024 = 0.2510 of the rays and two covers 0.5020. In the
  # office nearly every ray has a hard return in clear air (walls and
  # ceiling within 120 m; glass, ρ = 0.05, returns out to ~35 m).
  - {metric: lidar_hard_return_fraction, min: 0.95, window: {from_s: 0, to_s: 8}}
  - {metric: lidar_hard_return_fraction, max: 0.749, window: {during: left}}
  - {metric: lidar_hard_return_fraction, min: 0.70, window: {during: left}}
  - {metric: lidar_cover_return_fraction, max: 0, window: {during: left}}
  - {metric: lidar_hard_return_fraction, max: 0.498, window: {during: front}}
  - {metric: lidar_hard_return_fraction, min: 0.45, window: {during: front}}
  - {metric: lidar_points_per_scan, max: 0, window: {during: blocked}}
  # Held at 0.8 m the cover returns every ray of its sector (label 2).
  - {metric: lidar_cover_return_fraction, min: 0.2509, window: {during: held_off}}
  - {metric: lidar_cover_return_fraction, max: 0.2511, window: {during: held_off}}
  - {metric: lidar_hard_return_fraction, min: 0.95, window: {from_s: 38, to_s: 48}}
  # The inertial estimate does not care (dead reckoning uses no LiDAR).
  - {metric: distance_m, estimator: dr, min: 30.0}
