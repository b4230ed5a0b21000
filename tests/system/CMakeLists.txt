# System tests: irpos-service as a separate process, seen through DDS from the test process
# (fix/pose content, QoS, discovery server) and its command line on bad input. ctest label:
# system. They spawn processes and run for seconds, so each has a TIMEOUT and runs alone
# (RUN_SERIAL): frame drops under a loaded CI machine would show up as lost sequence numbers.
add_executable(irpos_system_tests
  cross_process_test.cpp
  qos_test.cpp
  discovery_server_test.cpp)
target_link_libraries(irpos_system_tests PRIVATE
  irpos_dds_msgs irpos_sim irpos_vision fastrtps fastcdr GTest::gtest_main irpos_warnings)
target_compile_definitions(irpos_system_tests PRIVATE
  IRPOS_SERVICE_EXE="$<TARGET_FILE:irpos-service>")
add_dependencies(irpos_system_tests irpos-service)
gtest_discover_tests(irpos_system_tests PROPERTIES LABELS system TIMEOUT 60 RUN_SERIAL TRUE)

# irpos-service's command line on bad input: exit code 2 and a message naming the problem.
# run_service_cli.cmake is run_cli.cmake matching stdout + stderr: spdlog logs to stdout.
set(run_cli ${CMAKE_CURRENT_SOURCE_DIR}/run_service_cli.cmake)
set(service_exe $<TARGET_FILE:irpos-service>)
set(unknown_key_yaml ${CMAKE_CURRENT_BINARY_DIR}/unknown_key.yaml)
file(WRITE ${unknown_key_yaml} "source: sim:roll\ndds:\n  domian_id: 3\n")
set(cli_cases
  "unknown_scheme|--source|foo:bar|2|unknown scheme 'foo'"
  "missing_v4l2_device|--source|v4l2:/dev/video99|2|no such device '/dev/video99'"
  "missing_dir|--source|dir:/nonexistent|2|/nonexistent"
  "domain_out_of_range|--domain-id|999|2|dds.domain_id: 999"
  "unknown_yaml_key|--config|${unknown_key_yaml}|2|dds.domian_id: unknown key")
foreach(case IN LISTS cli_cases)
  string(REPLACE "|" ";" parts "${case}")
  list(GET parts 0 name)
  list(GET parts 1 flag)
  list(GET parts 2 value)
  list(GET parts 3 rc)
  list(GET parts 4 regex)
  add_test(NAME irpos_service_cli_${name}
    COMMAND ${CMAKE_COMMAND} -DEXE=${service_exe} "-DARGS=${flag}|${value}" -DEXPECT_RC=${rc}
      "-DEXPECT_OUTPUT=${regex}" -P ${run_cli})
  set_tests_properties(irpos_service_cli_${name} PROPERTIES LABELS system TIMEOUT 30)
endforeach()

# A replay folder with one unreadable PNG: the frame is skipped with a warning, the replay ends
# by itself (dir: sources are finite) and the service exits 0. DDS on lo only, its own domain.
set(bad_golden ${CMAKE_CURRENT_BINARY_DIR}/golden_one_garbage_png)
file(REMOVE_RECURSE ${bad_golden})
file(COPY ${PROJECT_SOURCE_DIR}/tests/data/golden/ DESTINATION ${bad_golden})
file(WRITE ${bad_golden}/frame_000003.png "this is not a PNG\n")
set(lo_xml ${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml)
add_test(NAME irpos_service_cli_dir_with_garbage_png
  COMMAND ${CMAKE_COMMAND} -DEXE=${service_exe}
    "-DARGS=--source|dir:${bad_golden}|--domain-id|232|--xml-profiles|${lo_xml}"
    -DEXPECT_RC=0 "-DEXPECT_OUTPUT=skipping.*frame_000003.*stopped: 5 frames in, 5 out"
    -P ${run_cli})
set_tests_properties(irpos_service_cli_dir_with_garbage_png PROPERTIES LABELS system TIMEOUT 30)
