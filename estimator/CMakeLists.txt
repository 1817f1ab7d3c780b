# IMU preintegration on the manifold (Forster et al. 2017) and static
# initialisation: Eigen only, used by the LiDAR-inertial estimator.
gauntlet_library(gauntlet_estimator_imu ${CMAKE_CURRENT_SOURCE_DIR}/imu PUBLIC gauntlet_core)

# Degeneracy and observability math of the adaptive state direction (PCA
# feature weights, per-axis confidences, Gelfand alignment risk): Eigen only.
gauntlet_library(gauntlet_estimator_lidar ${CMAKE_CURRENT_SOURCE_DIR}/lidar PUBLIC gauntlet_core)
# The scan-to-map registration solves with Ceres, kept PRIVATE: no Ceres
# type appears in a header under lidar/include.
find_package(Ceres CONFIG REQUIRED)
target_link_libraries(gauntlet_estimator_lidar PRIVATE Ceres::ceres)

# The stereo visual odometry engine: OpenCV and Ceres PRIVATE, no type of
# either in a header under visual/include.
find_package(OpenCV REQUIRED COMPONENTS core imgproc video calib3d)
gauntlet_library(gauntlet_estimator_visual ${CMAKE_CURRENT_SOURCE_DIR}/visual PUBLIC gauntlet_core
                 PRIVATE Ceres::ceres opencv_core opencv_imgproc opencv_video opencv_calib3d)

# Adaptive engine selection: engine contributions and their switches (Eigen only).
gauntlet_library(gauntlet_estimator_fusion ${CMAKE_CURRENT_SOURCE_DIR}/fusion PUBLIC gauntlet_core)

# The learned inertial odometry: libtorch is PRIVATE to this library and no
# torch type appears in a header under learned_imu/include.
find_package(Torch REQUIRED)
# Its estimator (`learned_imu`) implements the interface of estimator/include.
gauntlet_library(gauntlet_estimator_learned_imu ${CMAKE_CURRENT_SOURCE_DIR}/learned_imu
                 PUBLIC gauntlet_core gauntlet_estimator_imu gauntlet_estimator_fusion PRIVATE ${TORCH_LIBRARIES})
target_include_directories(gauntlet_estimator_learned_imu PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
separate_arguments(torch_flags UNIX_COMMAND "${TORCH_CXX_FLAGS}")
target_compile_options(gauntlet_estimator_learned_imu PRIVATE ${torch_flags})

# The estimator interface, the factory and the baselines. The learned
# engine's header (no torch type) is part of super_odometry's parameters.
gauntlet_library(gauntlet_estimator ${CMAKE_CURRENT_SOURCE_DIR}
                 PUBLIC gauntlet_core gauntlet_estimator_imu gauntlet_estimator_lidar gauntlet_estimator_visual
                        gauntlet_estimator_fusion gauntlet_estimator_learned_imu)
