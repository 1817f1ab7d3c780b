# Unit tests for estimator/. The IMU model generates the Monte-Carlo inputs;
# only the test links it, the estimator library itself never sees sensors/.
gauntlet_test(estimator_imu_dead_reckoning_test SOURCES imu_dead_reckoning_test.cpp
              LIBS gauntlet_estimator gauntlet_sensors_imu)
gauntlet_test(estimator_imu_preintegration_test SOURCES imu_preintegration_test.cpp
              LIBS gauntlet_estimator_imu)
gauntlet_test(estimator_lidar_observability_test SOURCES lidar_observability_test.cpp
              LIBS gauntlet_estimator_lidar)
gauntlet_test(estimator_voxel_map_test SOURCES voxel_map_test.cpp
              LIBS gauntlet_estimator_lidar)
gauntlet_test(estimator_deskew_test SOURCES deskew_test.cpp
              LIBS gauntlet_estimator_lidar)
# The pose manifold is private to the library (it is a Ceres type); its test
# reaches it from src/ and links Ceres itself.
find_package(Ceres CONFIG REQUIRED)
gauntlet_test(estimator_scan_registration_test SOURCES scan_registration_test.cpp
              LIBS gauntlet_estimator_lidar Ceres::ceres)
target_include_directories(estimator_scan_registration_test PRIVATE
                           ${CMAKE_SOURCE_DIR}/estimator/lidar/src)
gauntlet_test(estimator_lidar_preprocess_test SOURCES lidar_preprocess_test.cpp
              LIBS gauntlet_estimator_lidar)
# The learned inertial odometry's data, network and adapters (libtorch stays
# inside the library; the test sees only its headers).
gauntlet_test(estimator_learned_imu_test SOURCES learned_imu_test.cpp
              LIBS gauntlet_estimator_learned_imu)
# The stereo visual odometry engine against a room ray-cast in the test.
gauntlet_test(estimator_visual_odometry_test SOURCES visual_odometry_test.cpp
              LIBS gauntlet_estimator_visual)
# Adaptive engine selection: contributions and switches.
gauntlet_test(estimator_engine_selection_test SOURCES engine_selection_test.cpp
              LIBS gauntlet_estimator_fusion)
# The inertial core shared by the exteroceptive estimators.
gauntlet_test(estimator_inertial_filter_test SOURCES inertial_filter_test.cpp
              LIBS gauntlet_estimator)
