# The scenario loader is compiled into its test directly, so it is tested
# without the modules gauntlet_harness links (it needs only their headers).
gauntlet_test(scenario_loader_test
  SOURCES
    scenario_loader_test.cpp
    ${CMAKE_SOURCE_DIR}/harness/src/scenario_loader.cpp
    ${CMAKE_SOURCE_DIR}/harness/src/scenario_route.cpp
    ${CMAKE_SOURCE_DIR}/sensors/lidar/src/lidar_config.cpp
  LIBS gauntlet_core gauntlet_eval gauntlet_sensors_camera yaml-cpp nlohmann_json::nlohmann_json)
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

# The shipped learned-IMU weights: their card's generator hash against the
# dataset file's current one (stale weights), and their shape.
if(TARGET gauntlet_harness)
  gauntlet_test(harness_learned_imu_model_test
    SOURCES learned_imu_model_test.cpp
    LIBS gauntlet_harness nlohmann_json::nlohmann_json)
endif()

# The paper's learned-IMU claims on the shipped weights: shared against
# single-platform models, against constant speed on held-out stop-and-go,
# and LoRA against full fine-tuning on the unseen atv. One process, since
# its tests share the data it generates (about 50 min of simulated driving
# with the LiDAR-inertial odometry): about 8 min on 2 cores, so `long`.
if(TARGET gauntlet_harness)
  add_executable(harness_learned_imu_claims_test learned_imu_claims_test.cpp)
  target_link_libraries(harness_learned_imu_claims_test PRIVATE gauntlet_harness nlohmann_json::nlohmann_json
    GTest::gtest GTest::gtest_main)
  target_compile_definitions(harness_learned_imu_claims_test PRIVATE GAUNTLET_SOURCE_ROOT="${GAUNTLET_SOURCE_ROOT}")
  gauntlet_warnings(harness_learned_imu_claims_test)
  add_test(NAME harness.learned_imu_claims COMMAND harness_learned_imu_claims_test)
  set_tests_properties(harness.learned_imu_claims PROPERTIES LABELS "long" PROCESSORS 2)
endif()
