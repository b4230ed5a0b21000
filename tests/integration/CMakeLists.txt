# Integration tests: golden frames, render -> detect -> resect round trips, the accuracy
# requirements (irpos_eval), bad input, and irpos-eval's command line. ctest label: integration.
add_executable(irpos_integration_tests
  golden_test.cpp
  golden_hard_test.cpp
  roundtrip_test.cpp
  accuracy_test.cpp
  bad_input_test.cpp
  continuity_test.cpp
  body_test.cpp
  body_track_test.cpp
  handover_test.cpp
  site_test.cpp
  threshold_pass_test.cpp)
target_link_libraries(irpos_integration_tests PRIVATE
  irpos_vision irpos_body irpos_sim irpos_replay irpos_eval irpos_photometry_store
  irpos_test_support opencv_core GTest::gtest_main irpos_warnings)
target_compile_definitions(irpos_integration_tests PRIVATE
  IRPOS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  IRPOS_TEST_CACHE_DIR="${CMAKE_CURRENT_BINARY_DIR}")
gtest_discover_tests(irpos_integration_tests PROPERTIES LABELS integration)

# irpos-eval's command line: exit codes and messages (run_cli.cmake checks them strictly).
set(run_cli ${CMAKE_CURRENT_SOURCE_DIR}/run_cli.cmake)
set(golden ${PROJECT_SOURCE_DIR}/tests/data/golden)
set(garbage_calibration ${CMAKE_CURRENT_BINARY_DIR}/garbage_calibration.yaml)
file(WRITE ${garbage_calibration} "this: is: not [ a calibration\n  }}} %%% :::\n")

add_test(NAME irpos_eval_cli_unknown_scenario
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:irpos-eval> "-DARGS=--scenario|nope"
    -DEXPECT_RC=2 "-DEXPECT_STDERR=--scenario: nope not in" -P ${run_cli})
# Bad input is said before the calibration flight is learned (a minute or more), not after it.
add_test(NAME irpos_eval_cli_missing_dir
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:irpos-eval> "-DARGS=--dir|/nonexistent"
    -DEXPECT_RC=2 "-DEXPECT_STDERR='/nonexistent'" "-DREJECT_STDERR=photometry learned"
    -P ${run_cli})
add_test(NAME irpos_eval_cli_site_scenario_needs_irpos
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:irpos-eval> "-DARGS=--scenario|hall|-p|paper"
    -DEXPECT_RC=2 "-DEXPECT_STDERR=scenario hall has several LED sets" -P ${run_cli})
add_test(NAME irpos_eval_cli_golden_json
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:irpos-eval> "-DARGS=--dir|${golden}|--json"
    -DEXPECT_RC=0 -DEXPECT_JSON_SCENARIOS=6 -P ${run_cli})
add_test(NAME irpos_eval_cli_garbage_calibration
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:irpos-eval>
    "-DARGS=--calibration|${garbage_calibration}|--scenario|roll|--frames|1"
    -DEXPECT_RC=2 "-DEXPECT_STDERR=calibration '${garbage_calibration}'" -P ${run_cli})
# A calibration flight recorded with another camera is learned with that folder's
# calibration.yaml, not with the reference camera: here one whose image size is not the frames',
# which must be named (exit 2), not learned from silently with the wrong intrinsics.
set(other_camera_flight ${CMAKE_CURRENT_BINARY_DIR}/other_camera_flight)
file(COPY ${golden}/ DESTINATION ${other_camera_flight})
file(READ ${golden}/calibration.yaml golden_calibration)
string(REPLACE "image_width: 752" "image_width: 640" other_calibration "${golden_calibration}")
file(WRITE ${other_camera_flight}/calibration.yaml "${other_calibration}")
add_test(NAME irpos_eval_cli_photometry_from_uses_the_folders_camera
  COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:irpos-eval>
    "-DARGS=--photometry-from|${other_camera_flight}|--scenario|roll|--frames|1"
    -DEXPECT_RC=2 "-DEXPECT_STDERR=its calibration.yaml" -P ${run_cli})
set_tests_properties(irpos_eval_cli_unknown_scenario irpos_eval_cli_missing_dir
  irpos_eval_cli_site_scenario_needs_irpos irpos_eval_cli_golden_json irpos_eval_cli_garbage_calibration
  irpos_eval_cli_photometry_from_uses_the_folders_camera PROPERTIES LABELS integration)
