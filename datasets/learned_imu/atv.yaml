gauntlet_dataset: 1
name: learned_imu_atv
description: >
  The unseen domain of the learned inertial odometry: a fast, heavy
  all-terrain vehicle on a large outdoor trail (up to 15 m/s, where the
  training platforms move at 1-2.5 m/s). `train` is the at most 60 s that
  online adaptation may use; `test` is held out.
sequences:
  - {scenario: scenarios/atv_trail_adapt.yaml, split: train}
  - {scenario: scenarios/atv_figure8_test.yaml, split: test}
