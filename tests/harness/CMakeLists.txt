# The scenario loader is compiled into its test directly, so it is tested
# without the modules gauntlet_harness links (it needs only their headers).
gauntlet_test(scenario_loader_test
  SOURCES
    scenario_loader_test.cpp
    ${CMAKE_SOURCE_DIR}/harness/src/scenario_loader.cpp
    ${CMAKE_SOURCE_DIR}/harness/src/scenario_route.cpp
    ${CMAKE_SOURCE_DIR}/sensors/lidar/src/lidar_config.cpp
  LIBS gauntlet_core gauntlet_sensors_camera yaml-cpp nlohmann_json::nlohmann_json)
target_include_directories(scenario_loader_test PRIVATE
  ${CMAKE_SOURCE_DIR}/harness/include
  ${CMAKE_SOURCE_DIR}/estimator/include
  ${CMAKE_SOURCE_DIR}/eval/include
  ${CMAKE_SOURCE_DIR}/sensors/imu/include
  ${CMAKE_SOURCE_DIR}/sensors/lidar/include
  ${CMAKE_SOURCE_DIR}/core/include)

# The run loop and replay against the real catalog (assets/worlds, platforms,
# presets, estimators): determinism over seeds, threads and added sensors.
if(TARGET gauntlet_harness)
  gauntlet_test(harness_runner_test
    SOURCES runner_test.cpp
    LIBS gauntlet_harness nlohmann_json::nlohmann_json)
  # The LiDAR-inertial odometry in the run loop: accuracy against dead
  # reckoning, the baseline identity, replay, diagnostics, loader checks.
  gauntlet_test(harness_lidar_inertial_test
    SOURCES lidar_inertial_test.cpp
    LIBS gauntlet_harness)
  # The LiDAR's scenario fields and the degradation types, against the
  # real catalog (presets, checks).
  gauntlet_test(harness_scenario_lidar_test
    SOURCES scenario_lidar_test.cpp
    LIBS gauntlet_harness)
  # The cameras' scenario fields and events, against the real catalog.
  gauntlet_test(harness_scenario_camera_test
    SOURCES scenario_camera_test.cpp
    LIBS gauntlet_harness)
endif()

# The reference alignment risk of a scan (the yardstick of the adaptive
# state direction's flags) on hand-built scans of known geometry.
if(TARGET gauntlet_harness)
  gauntlet_test(harness_alignment_reference_test
    SOURCES alignment_reference_test.cpp
    LIBS gauntlet_harness)
endif()

# The learned inertial odometry's data from the run loop, dataset files and
# their generator hash, and a tiny model trained on harness data.
if(TARGET gauntlet_harness)
  gauntlet_test(harness_learned_imu_data_test
    SOURCES learned_imu_data_test.cpp
    LIBS gauntlet_harness)
endif()
