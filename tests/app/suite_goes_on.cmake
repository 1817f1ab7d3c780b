# A suite reports a scenario that cannot run as failed and runs the rest:
# exit 2 (bad input), every scenario in the summary and in junit.xml, the
# good ones' reports written. Two scenarios of one name are refused before
# anything runs, since each writes to <out>/<name>.
include(${CMAKE_CURRENT_LIST_DIR}/cli_test_util.cmake)

file(READ "${FIXTURES}/short_box.yaml" box)
set(dir "${WORK}/scenarios")
string(REPLACE "name: short_box" "name: a_box" a "${box}")
string(REPLACE "name: short_box" "name: c_box" c "${box}")
# It loads, but a LiDAR cover needs a LiDAR (validate says so too).
string(REPLACE "name: short_box" "name: b_box" b "${box}")
string(APPEND b "degradations:\n  - {type: lidar_mask, name: m, from_s: 1, to_s: 2, az_from_deg: 0, az_to_deg: 90, range_m: 0.2}\n")
file(WRITE "${dir}/a.yaml" "${a}")
file(WRITE "${dir}/b.yaml" "${b}")
file(WRITE "${dir}/c.yaml" "${c}")

gauntlet(suite suite "${dir}" --out "${WORK}/out" --no-progress)
expect_exit(suite 2)
expect_contains("${suite_output}" "degradations[0].type = lidar_mask: the scenario has no LiDAR" "suite")
expect_matches("${suite_output}" "a_box +1 +dr .*PASS" "suite summary")
expect_matches("${suite_output}" "b_box .*ERROR" "suite summary")
expect_matches("${suite_output}" "c_box +1 +dr .*PASS" "suite summary")
expect_file("${WORK}/out/a_box/report.json")
expect_file("${WORK}/out/c_box/report.json")
file(READ "${WORK}/out/junit.xml" junit)
foreach(name a_box b_box c_box)
  expect_contains("${junit}" "${name}" "junit.xml")
endforeach()

file(WRITE "${dir}/d.yaml" "${a}")
gauntlet(twice suite "${dir}" --out "${WORK}/twice" --no-progress)
expect_exit(twice 2)
expect_contains("${twice_output}" "name = a_box: already the name of" "suite")
if(EXISTS "${WORK}/twice")
  message(FATAL_ERROR "${WORK}/twice: written by a suite refused before running")
endif()

# validate finds what the run would reject.
gauntlet(check validate "${dir}/b.yaml")
expect_exit(check 2)
expect_contains("${check_output}" "the scenario has no LiDAR" "validate")

# A run that fails once it has started (here its estimator's model file is
# missing) leaves no earlier report behind in its folder.
string(REPLACE "{name: dr, type: imu_dead_reckoning}" "{name: dr, type: learned_imu, params: {model: no_such_model.pt}}"
       broken "${a}")
file(WRITE "${WORK}/broken.yaml" "${broken}")
gauntlet(first run "${dir}/a.yaml" --out "${WORK}/same" --no-progress)
expect_exit(first 0)
expect_file("${WORK}/same/report.json")
gauntlet(second run "${WORK}/broken.yaml" --out "${WORK}/same" --no-progress)
expect_exit(second 2)
expect_contains("${second_output}" "no_such_model.pt" "run")
if(EXISTS "${WORK}/same/report.json")
  message(FATAL_ERROR "${WORK}/same/report.json: an earlier run's report left beside a run that failed")
endif()
