gauntlet: 1
name: glare_office_ugv
description: >
  A work lamp down the corridor: a wheeled robot drives east along the
  office's main corridor towards a bright lamp standing in it 20 m ahead
  (at x = 4 m, 0.6 m up, nearly straight ahead), switched on from 4 s to
  9 s. The veiling glare floods the middle of the frame, auto-exposure
  turns down to hold the mean, and the rest of the scene sinks into the
  dark: most corners go. They come back when the lamp is off. (The office
  is closed: a sun outside it is behind a wall and gives no glare.)
seed: 1
seeds: 1
duration_s: 14
world: office
platform: ugv
route: short_loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  camera: {preset: mono_640x480, rate_hz: 10}
estimators:
  - {name: dr, type: imu_dead_reckoning}
degradations:
  - {type: glare, name: lamp_ahead, from_s: 4, to_s: 9, source: point, position_m: [4, 0, 0.6], intensity: 30, radius_px: 20}
expect:
  # Clear: measured 240.5 corners per frame.
  - {metric: camera_corners, min: 200, window: {from_s: 0, to_s: 4}}
  # Glare (after auto-exposure's first half second): measured 25.3.
  - {metric: camera_corners, max: 60, window: {from_s: 4.5, to_s: 9}}
  # Auto-exposure holds the mean grey level (measured 105.8 in glare) while
  # the contrast of the scene falls.
  - {metric: camera_mean_intensity, min: 90, window: {from_s: 4.5, to_s: 9}}
  - {metric: camera_mean_intensity, max: 120, window: {from_s: 4.5, to_s: 9}}
  # Recovered: measured 257.3.
  - {metric: camera_corners, min: 200, window: {from_s: 10, to_s: 14}}
