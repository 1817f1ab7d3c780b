gauntlet_dataset: 1
name: learned_imu
description: >
  Training, validation and held-out data of the learned inertial odometry:
  every platform but atv in several worlds, with turns, stairs and
  stop-and-go speed profiles; IMU, truth, and the LiDAR-inertial odometry's
  attitude and biases.
sequences:
  - {scenario: scenarios/ugv_office_loop.yaml, split: train}
  - {scenario: scenarios/ugv_office_rect_stops.yaml, split: train}
  - {scenario: scenarios/ugv_tunnel.yaml, split: train}
  - {scenario: scenarios/ugv_open_field_figure8.yaml, split: train}
  - {scenario: scenarios/ugv_corridor_stop_and_go.yaml, split: train}
  - {scenario: scenarios/quadruped_office_loop.yaml, split: train}
  - {scenario: scenarios/quadruped_multi_floor_tour.yaml, split: train}
  - {scenario: scenarios/quadruped_tunnel.yaml, split: train}
  - {scenario: scenarios/quadrotor_open_field_loop.yaml, split: train}
  - {scenario: scenarios/quadrotor_office_rect_stops.yaml, split: train}
  - {scenario: scenarios/quadrotor_multi_floor_tour.yaml, split: train}
  - {scenario: scenarios/handheld_office_loop.yaml, split: train}
  - {scenario: scenarios/handheld_tunnel.yaml, split: train}
  - {scenario: scenarios/handheld_multi_floor_tour.yaml, split: train}
  - {scenario: scenarios/ugv_multi_floor_ground_loop.yaml, split: validation}
  - {scenario: scenarios/quadruped_multi_floor_ground_loop.yaml, split: validation}
  - {scenario: scenarios/quadrotor_tunnel.yaml, split: validation}
  - {scenario: scenarios/handheld_office_short_loop.yaml, split: validation}
  - {scenario: scenarios/ugv_corridor_stop_and_go_test.yaml, split: test}
  - {scenario: scenarios/handheld_corridor_stop_and_go_test.yaml, split: test}
  - {scenario: scenarios/ugv_corridor_stop_and_go_fast.yaml, split: train}
  - {scenario: scenarios/quadruped_corridor_stop_and_go.yaml, split: train}
  - {scenario: scenarios/handheld_corridor_stop_and_go.yaml, split: train}
  - {scenario: scenarios/quadrotor_corridor_stop_and_go.yaml, split: train}
  - {scenario: scenarios/ugv_open_field_figure8_slow.yaml, split: train}
  - {scenario: scenarios/quadruped_open_field_figure8_slow.yaml, split: train}
  - {scenario: scenarios/handheld_open_field_figure8_slow.yaml, split: train}
