# Tests of the `gauntlet` command line (app/main.cpp): exit codes (0 pass,
# 1 assertion failed, 2 bad input), messages, list, --seed and replay. Each
# is a CMake script (cli_test_util.cmake) that runs short scenarios (5 s of
# simulated time, well under a second each) in its own work folder under
# this directory's build tree.

if(NOT TARGET gauntlet)
  return()
endif()

# gauntlet_cli_test(NAME): tests/app/NAME.cmake as CTest test app.NAME.
function(gauntlet_cli_test name)
  add_test(NAME app.${name}
           COMMAND ${CMAKE_COMMAND}
                   -DGAUNTLET=$<TARGET_FILE:gauntlet>
                   -DSOURCE_ROOT=${CMAKE_SOURCE_DIR}
                   -DFIXTURES=${CMAKE_CURRENT_SOURCE_DIR}/fixtures
                   -DWORK=${CMAKE_CURRENT_BINARY_DIR}/${name}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cmake)
  set_tests_properties(app.${name} PROPERTIES LABELS unit TIMEOUT 60)
endfunction()

gauntlet_cli_test(validate_unknown_key)
gauntlet_cli_test(run_assertion_fails)
gauntlet_cli_test(run_passes)
gauntlet_cli_test(list)
gauntlet_cli_test(seed)
gauntlet_cli_test(replay)
gauntlet_cli_test(replay_estimator)
gauntlet_cli_test(replay_without_sensors)
gauntlet_cli_test(bad_options)
gauntlet_cli_test(suite_goes_on)
