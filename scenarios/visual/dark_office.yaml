gauntlet: 1
name: dark_office
description: >
  The lights go out with a LiDAR and a stereo pair on board: a wheeled robot
  with a VLP-16 and a 640x480 stereo camera (12 cm baseline, 10 Hz) drives
  the office's short loop; from 12 s to 22 s every light is off. The
  super_odometry's engine selection must switch vision off while the frames
  hold only noise and back on once they return, without flapping, while the
  LiDAR keeps the estimate: vision's loss costs nothing.
seed: 1
seeds: 5
duration_s: 40
world: office
platform: ugv
route: short_loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
  camera: {preset: stereo_640x480, rate_hz: 10}
estimators:
  - {name: so, type: super_odometry}
degradations:
  - {type: darkness, name: lights_out, from_s: 12, to_s: 22, level: 0}
expect:
  # Vision is on in the light before the lights go out.
  - {metric: engine_on_fraction, estimator: so, engine: vision, min: 1, window: {from_s: 2, to_s: 12}}
  # In the dark the engine gives no pose: its contribution is 0, and after
  # the 3 s window it is off (3.1 s measured on seed 1). Once the light is
  # back, auto-exposure settles within a few frames and the would-be
  # contribution stays above 10 % for the 1 s window (1.2 s measured).
  - {event: engine_off, engine: vision, estimator: so, within_s: 4, after: lights_out}
  - {event: engine_on, engine: vision, estimator: so, within_s: 4, after: lights_out}
  # At most 2 switches per transition (8 s after each).
  - {metric: engine_switches, estimator: so, engine: vision, max: 2, window: {from_s: 12, to_s: 20}}
  - {metric: engine_switches, estimator: so, engine: vision, max: 2, window: {from_s: 22, to_s: 30}}
  # The LiDAR is never switched off, and the estimate holds.
  - {metric: engine_on_fraction, estimator: so, engine: lidar, min: 1}
  - {metric: ate_rmse_m, estimator: so, max: 0.3}
