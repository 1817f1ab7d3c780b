gauntlet_dataset: 1
name: learned_imu_atv
description: >
  The unseen domain of the learned inertial odometry: a fast, heavy
  all-terrain vehicle on a large outdoor trail (8-15 m/s, where the
  training platforms move at 1-2.5 m/s). `train` is the 60 s that online
  adaptation may use, a serpentine with its speed swept; `test` is held
  out: one lap of the trail itself, another route and another seed.
sequences:
  - {scenario: scenarios/atv_serpentine_adapt.yaml, split: train}
  - {scenario: scenarios/atv_trail_test.yaml, split: test}
