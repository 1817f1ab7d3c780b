gauntlet: 1
name: quadrotor_office_rect_stops
description: >
  Learned inertial odometry data (train): the quadrotor in office, the short-loop rectangle at 1.5 m/s, hovering 1.5 s at each corner.
  The LiDAR-inertial odometry supplies the attitude and biases the network's
  input is corrected with, as on line.
seed: 1
seeds: 1
duration_s: 120
world: office
platform: quadrotor
route: {type: waypoints, closed: true, points: [[-20, 0, 0, 1.5, 1.5], [-5, 0, 0, 1.5, 1.5], [-5, 8, 0, 1.5, 1.5], [-20, 8, 0, 1.5, 1.5]]}
sensors:
  imu: {preset: d435i, rate_hz: 200}
  lidar: {preset: vlp16, rate_hz: 10}
# The LiDAR-inertial odometry the shipped models were trained with: no
# vision, no engine selection.
estimators:
  - {name: so, type: super_odometry, params: {vision: false, engine_selection: false, learned_inertial: false}}
