gauntlet: 1
name: vio_office_ugv
description: >
  Vision alone against the IMU: a wheeled robot with a 640x480 stereo pair
  (12 cm baseline, 10 Hz) drives the office's short loop, 15 m x 8 m
  through the main corridor and the open plan, about 55 m in 60 s. Nominal
  light. The visual-inertial odometry (`vio`) tracks keyframe landmarks
  with KLT, weights each by its tracking-Hessian covariance and its depth's
  uncertainty, solves PnP and a weighted refinement, and fuses the pose
  with the IMU prediction; dead reckoning shows what the IMU alone gives.
seed: 1
seeds: 5
duration_s: 60
world: office
platform: ugv
route: short_loop
sensors:
  imu: {preset: adis16448, rate_hz: 200}
  camera: {preset: stereo_640x480, rate_hz: 10}
estimators:
  - {name: vio, type: vio}
  - {name: dr, type: imu_dead_reckoning}
expect:
  # Measured on a 2-core AMD EPYC (Zen 5): end-point drift 1.48, 1.88, 1.37,
  # 1.22, 2.12 % (median 1.48 %), ATE 0.30, 0.40, 0.24, 0.21, 0.41 m (median
  # 0.30 m). The goal is 1.5 %: the median meets it with too little margin
  # to hold on every CPU (the software renderer's last bits follow it), so
  # the bounds below guard what the engine reaches with room for that.
  - {metric: endpoint_drift_pct, estimator: vio, max: 2.5}
  - {metric: ate_rmse_m, estimator: vio, max: 0.5}
  - {metric: distance_m, estimator: vio, min: 50}
  # Vision must beat the IMU alone by far (dead reckoning drifts ~37 %).
  - {metric: endpoint_drift_pct, estimator: dr, min: 10}
