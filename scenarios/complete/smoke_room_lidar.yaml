gauntlet: 1
name: smoke_room_lidar
description: >
  Dense smoke fills the calibration room around a handheld OS1-64 and
  clears again. In clear air every ray returns from a wall; in the smoke
  (α = 2/m, visibility 1.5 m) the walls vanish and the scan turns into a
  shell of low-intensity medium returns around the sensor, as real LiDARs
  see smoke.
seed: 1
seeds: 2
duration_s: 30
world: calibration_box
platform: handheld
route: center_hold
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: os1_64, rate_hz: 10, return_mode: strongest}
estimators:
  - {name: dr, type: imu_dead_reckoning}
degradations:
  - {type: smoke, name: smoke, from_s: 6, to_s: 24, center_m: [0, 0, 1.5], size_m: [10, 6, 3],
     alpha_per_m: 2.0, ramp_in_s: 4, ramp_out_s: 4}
expect:
  - {metric: lidar_hard_return_fraction, min: 0.999, window: {from_s: 0, to_s: 6}}
  - {metric: lidar_medium_return_fraction, max: 0, window: {from_s: 0, to_s: 6}}
  - {metric: lidar_hard_return_fraction, max: 0.001, window: {from_s: 10, to_s: 20}}
  - {metric: lidar_medium_return_fraction, min: 0.99, window: {from_s: 10, to_s: 20}}
  - {metric: lidar_hard_return_fraction, min: 0.999, window: {from_s: 24, to_s: 30}}
