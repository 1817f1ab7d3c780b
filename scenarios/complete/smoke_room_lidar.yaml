gauntlet: 1
name: smoke_room_lidar
description: >
  Dense smoke fills the calibration room around a handheld OS1-64 and
  clears again. In clear air every ray returns from a wall; in the smoke
  (α = 2/m, visibility 1.5 m) the walls vanish and the scan turns into a
  shell of low-intensity medium returns about 1.1 m around the sensor, as
  real LiDARs see smoke.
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
  # Clear air: the nearest surface is 3 m away (the long walls), the
  # farthest corner 6.3 m; K ρ cos θ / R² is far above the threshold.
  - {metric: lidar_hard_return_fraction, min: 0.999, window: {from_s: 0, to_s: 6}}
  - {metric: lidar_medium_return_fraction, max: 0, window: {from_s: 0, to_s: 6}}
  # Full density from 10 s to 20 s (the ramp ends at 10 s). The sensor is
  # 1.4 m above the floor, 1.6 m below the ceiling and 3 m from the nearest
  # wall; the OS1-64's ±16.6° beams meet floor and ceiling 4.9-5.6 m away.
  # The best hard return, the long wall at 3 m (ρ 0.9, normal incidence),
  # reads 25000 · 0.9 / 9 · e^{-2·2·3} = 0.015 against the threshold 1 with
  # receiver noise 0.25: P_detect = Φ(-3.9) < 1e-4 per ray.
  - {metric: lidar_hard_return_fraction, max: 0.001, window: {from_s: 10, to_s: 20}}
  # The medium's return (Hahner et al., DESIGN §3) peaks 1.12 m out with
  # intensity K π max P = 25000 · 4.14e-4 = 10.3 (brute-force quadrature of
  # the pulse integral, as in tests/sensors/lidar_test.cpp), well above the
  # threshold: every ray returns from the smoke, at that intensity (±5 %
  # for the receiver noise and the quantisation to whole counts).
  - {metric: lidar_medium_return_fraction, min: 0.999, window: {from_s: 10, to_s: 20}}
  - {metric: lidar_mean_intensity, min: 9.8, window: {from_s: 10, to_s: 20}}
  - {metric: lidar_mean_intensity, max: 10.9, window: {from_s: 10, to_s: 20}}
  - {metric: lidar_hard_return_fraction, min: 0.999, window: {from_s: 24, to_s: 30}}
