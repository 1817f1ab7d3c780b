gauntlet_library(gauntlet_harness ${CMAKE_CURRENT_SOURCE_DIR}
  PUBLIC gauntlet_core gauntlet_sim gauntlet_sensors gauntlet_estimator gauntlet_estimator_learned_imu gauntlet_eval
         gauntlet_reports
  PRIVATE yaml-cpp nlohmann_json::nlohmann_json)
