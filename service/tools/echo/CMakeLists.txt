# irpos-dds-echo: the service's fixes as JSON lines, read like any other DDS participant would
# (deployment checks: docker/test-container.sh; a look at a live service without ROS 2).
add_executable(irpos-dds-echo main.cpp)
target_link_libraries(irpos-dds-echo
  PRIVATE irpos_dds CLI11::CLI11 nlohmann_json::nlohmann_json irpos_warnings)
install(TARGETS irpos-dds-echo)

if(IRPOS_BUILD_TESTS)
  # Command line: --help works, bad arguments exit with 2 and name the problem.
  set(run_cli ${PROJECT_SOURCE_DIR}/tests/integration/run_cli.cmake)
  add_test(NAME irpos_dds_echo_cli_help COMMAND irpos-dds-echo --help)
  add_test(NAME irpos_dds_echo_cli_bad_domain
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:irpos-dds-echo> "-DARGS=--domain-id|300"
      -DEXPECT_RC=2 "-DEXPECT_STDERR=domain-id" -P ${run_cli})
  add_test(NAME irpos_dds_echo_cli_bad_vehicle
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:irpos-dds-echo> "-DARGS=--vehicle|1x"
      -DEXPECT_RC=2 "-DEXPECT_STDERR=vehicle name '1x'" -P ${run_cli})
  set_tests_properties(irpos_dds_echo_cli_help irpos_dds_echo_cli_bad_domain
    irpos_dds_echo_cli_bad_vehicle PROPERTIES LABELS unit TIMEOUT 30)
  # Against irpos-service in its own process, DDS on loopback only.
  add_test(NAME irpos_dds_echo_reads_service
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/echo_service_test.sh $<TARGET_FILE:irpos-service>
      $<TARGET_FILE:irpos-dds-echo> ${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml)
  set_tests_properties(irpos_dds_echo_reads_service PROPERTIES LABELS system TIMEOUT 60)
endif()
