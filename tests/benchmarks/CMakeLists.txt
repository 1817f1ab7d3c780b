# Google Benchmark targets (Google Benchmark 1.7). They are not registered
# with CTest: timing goals are measured here and judged by a person, never
# asserted in a timed test (STYLE.md, Tests).
#
# Running them (Release build; any build directory works):
#   cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
#   cmake --build build --target bench_sim_imu bench_imu bench_metrics bench_dead_reckoning
#   build/bin/bench_sim_imu --benchmark_repetitions=3 --benchmark_report_aggregates_only=true
#   build/bin/bench_imu
#   build/bin/bench_metrics
#   build/bin/bench_dead_reckoning
#   build/bin/bench_lidar_raw --benchmark_filter=office
# Useful flags: --benchmark_filter=<regex> (e.g. 'quadrotor'),
# --benchmark_format=json, --benchmark_out=<file>. `make bench` builds
# everything and runs bench_sim_imu.
#
#   bench_sim_imu         physics + IMU real-time factor per platform and world
#   bench_imu             ImuModel::Measure per sample
#   bench_metrics         eval::ComputeMetrics and eval::AllanDeviation
#   bench_dead_reckoning  ImuDeadReckoning::AddImu + Estimate per sample
#   bench_lidar           the LiDAR model: OS1-64 scans in office and tunnel, clear and smoky, 1 and 2 threads,
#                         and raw Embree on the same scene and rays
#   bench_lidar_raw       Embree RayScene of a 64 x 1024 scan vs raw rtcIntersect16 and mj_ray
#   bench_lidar_medium_return  MediumReturnModel::Evaluate per ray (table and running sums), MediumState::Segments
#   bench_camera          camera frames per second: mono and stereo 640 x 480, still, blurred, in fog; render; image metrics
#   bench_scan_registration  RegisterScan: 2,000 point-to-plane residuals, 1 or 4 associations, with and without the direction hook
#   bench_voxel_map       LiDAR front end on a VLP-16-sized sweep: downsampling, voxel-map update, 2000 plane / k-NN queries, deskew
#   bench_lidar_inertial  super_odometry per scan on 30 s of recorded VLP-16 and OS1-64 scans, and the fused step
#                         with a stereo camera (median, p99, max)
#   bench_visual_odometry  the stereo visual odometry engine per 640 x 480 pair: every frame, and a tracked frame alone
#   bench_learned_imu     the inertial network on one core: one window with the LSTM state carried; an adaptation step on 32 windows (LoRA and full)

if(NOT GAUNTLET_BUILD_BENCHMARKS)
  return()
endif()
find_package(benchmark REQUIRED)

# gauntlet_benchmark(NAME SOURCES... LIBS ...): one benchmark executable in
# bin/, built with the project's warnings.
function(gauntlet_benchmark name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark)
  gauntlet_warnings(${name})
endfunction()

# Modules are guarded until their sources exist (see each module's CMakeLists).
if(TARGET gauntlet_sim AND TARGET gauntlet_sensors_imu)
  gauntlet_benchmark(bench_sim_imu SOURCES sim_imu_benchmark.cpp
                     LIBS gauntlet_sim gauntlet_sensors_imu)
endif()
if(TARGET gauntlet_sensors_imu)
  gauntlet_benchmark(bench_imu SOURCES imu_model_benchmark.cpp LIBS gauntlet_sensors_imu)
endif()
if(TARGET gauntlet_eval)
  gauntlet_benchmark(bench_metrics SOURCES metrics_benchmark.cpp LIBS gauntlet_eval)
endif()
if(TARGET gauntlet_estimator)
  gauntlet_benchmark(bench_dead_reckoning SOURCES imu_dead_reckoning_benchmark.cpp
                     LIBS gauntlet_estimator)
endif()
if(TARGET gauntlet_sensors_lidar)
  # Embree and TBB are found in sensors/ (directory-scoped imported targets).
  find_package(embree 3.13 CONFIG REQUIRED)
  find_package(TBB CONFIG REQUIRED)
  gauntlet_benchmark(bench_lidar_raw SOURCES lidar_ray_scene_benchmark.cpp
                     LIBS gauntlet_sensors_lidar gauntlet_sim mujoco::mujoco embree TBB::tbb)
  target_include_directories(bench_lidar_raw PRIVATE ${CMAKE_SOURCE_DIR}/sensors/lidar/src)
endif()
if(TARGET gauntlet_sensors_lidar)
  gauntlet_benchmark(bench_lidar SOURCES lidar_benchmark.cpp
                     LIBS gauntlet_sensors_lidar gauntlet_sim mujoco::mujoco embree TBB::tbb)
  target_include_directories(bench_lidar PRIVATE ${CMAKE_SOURCE_DIR}/sensors/lidar/src)
endif()
if(TARGET gauntlet_sensors_lidar)
  gauntlet_benchmark(bench_lidar_medium_return SOURCES lidar_medium_return_benchmark.cpp
                     LIBS gauntlet_sensors_lidar)
  target_include_directories(bench_lidar_medium_return PRIVATE ${CMAKE_SOURCE_DIR}/sensors/lidar/src)
endif()
if(TARGET gauntlet_sensors_camera)
  gauntlet_benchmark(bench_camera SOURCES camera_benchmark.cpp LIBS gauntlet_sensors_camera gauntlet_sim)
endif()
if(TARGET gauntlet_estimator_lidar)
  gauntlet_benchmark(bench_voxel_map SOURCES voxel_map_benchmark.cpp LIBS gauntlet_estimator_lidar)
endif()
if(TARGET gauntlet_estimator_lidar)
  gauntlet_benchmark(bench_scan_registration SOURCES scan_registration_benchmark.cpp
                     LIBS gauntlet_estimator_lidar)
endif()
if(TARGET gauntlet_harness)
  gauntlet_benchmark(bench_lidar_inertial SOURCES lidar_inertial_benchmark.cpp LIBS gauntlet_harness)
  gauntlet_benchmark(bench_visual_odometry SOURCES visual_odometry_benchmark.cpp LIBS gauntlet_estimator_visual)
endif()
if(TARGET gauntlet_estimator_learned_imu)
  gauntlet_benchmark(bench_learned_imu SOURCES learned_imu_benchmark.cpp LIBS gauntlet_estimator_learned_imu)
endif()
