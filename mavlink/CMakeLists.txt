# MAVLink external vision: irpos_mavlink (framing, messages, ENU -> NED, TIMESYNC, the link core,
# UDP and serial transports, config; no DDS), irpos-mavlink (DDS body estimate -> MAVLink), its
# tests and the node-mavlink check.
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
add_library(irpos_mavlink
  src/body_slot.cpp
  src/dronecan.cpp
  src/dronecan_transport.cpp
  src/frame.cpp
  src/link.cpp
  src/messages.cpp
  src/ned.cpp
  src/serial.cpp
  src/timesync.cpp
  src/udp.cpp)
add_library(irpos::mavlink ALIAS irpos_mavlink)
target_include_directories(irpos_mavlink PUBLIC include)
target_link_libraries(irpos_mavlink
  PUBLIC irpos_common irpos_body Eigen3::Eigen
  PRIVATE spdlog::spdlog irpos_warnings)

# The binary's side: config (YAML, CLI, DDS settings) and the DDS body reader.
add_library(irpos_mavlink_app STATIC app/config.cpp app/dds_body.cpp app/transports.cpp
  app/udp_link.cpp app/serial_link.cpp app/dronecan_link.cpp)
target_include_directories(irpos_mavlink_app PUBLIC app)
target_link_libraries(irpos_mavlink_app
  PUBLIC irpos_mavlink irpos_dds irpos_dds_settings
  PRIVATE CLI11::CLI11 irpos_yaml spdlog::spdlog irpos_warnings)

add_executable(irpos-mavlink tools/mavlink_main.cpp)
target_compile_definitions(irpos-mavlink PRIVATE IRPOS_VERSION="${PROJECT_VERSION}")
target_link_libraries(irpos-mavlink PRIVATE irpos_mavlink_app irpos_common CLI11::CLI11
  spdlog::spdlog irpos_warnings)
install(TARGETS irpos-mavlink)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_mavlink_tests
    src/dronecan_test.cpp
    src/frame_test.cpp
    src/link_test.cpp
    src/ned_test.cpp
    src/timesync_test.cpp
    src/transport_test.cpp)
  target_link_libraries(irpos_mavlink_tests PRIVATE irpos_mavlink GTest::gtest_main
    irpos_warnings)
  gtest_discover_tests(irpos_mavlink_tests PROPERTIES LABELS unit TIMEOUT 60)

  add_executable(irpos_mavlink_config_tests app/config_test.cpp app/transports_test.cpp)
  target_link_libraries(irpos_mavlink_config_tests PRIVATE irpos_mavlink_app GTest::gtest_main
    irpos_warnings)
  target_compile_definitions(irpos_mavlink_config_tests PRIVATE
    IRPOS_MAVLINK_YAML="${CMAKE_CURRENT_SOURCE_DIR}/irpos-mavlink.yaml")
  gtest_discover_tests(irpos_mavlink_config_tests PROPERTIES LABELS unit TIMEOUT 60)

  # Independent check of the frames: the npm MAVLink library node-mavlink decodes what the link
  # wrote for known poses (tools/mavlink_fixture.cpp), as candied checks the DBC.
  find_program(IRPOS_NODE node)
  find_program(IRPOS_NPM npm)
  add_executable(irpos-mavlink-fixture tools/mavlink_fixture.cpp)
  target_link_libraries(irpos-mavlink-fixture PRIVATE irpos_mavlink nlohmann_json::nlohmann_json
    irpos_warnings)
  if(IRPOS_NODE AND IRPOS_NPM)
    # Copied to the build tree so node_modules never lands in the sources.
    set(mavlink_js_dir ${CMAKE_CURRENT_BINARY_DIR}/test-mavlink)
    set(IRPOS_MAVLINK_JS_DIR ${mavlink_js_dir} CACHE INTERNAL "node-mavlink test folder")
    foreach(f package.json package-lock.json decode.mjs fixture.test.mjs udp.test.mjs
        dronecan.test.mjs dronecan_spec.mjs dronecan_spec.test.mjs dronecan_uml.test.mjs)
      configure_file(test-mavlink/${f} ${mavlink_js_dir}/${f} COPYONLY)
    endforeach()
    add_test(NAME mavlink_npm_ci COMMAND ${IRPOS_NPM} ci --no-audit --no-fund
      WORKING_DIRECTORY ${mavlink_js_dir})
    add_test(NAME mavlink_fixture COMMAND irpos-mavlink-fixture ${mavlink_js_dir})
    add_test(NAME mavlink_node_decoder COMMAND ${IRPOS_NODE} --test fixture.test.mjs
      dronecan.test.mjs dronecan_spec.test.mjs
      WORKING_DIRECTORY ${mavlink_js_dir})
    set_tests_properties(mavlink_npm_ci PROPERTIES LABELS integration
      FIXTURES_SETUP mavlink_npm RESOURCE_LOCK mavlink_npm)
    set_tests_properties(mavlink_fixture PROPERTIES LABELS integration
      FIXTURES_SETUP mavlink_frames)
    set_tests_properties(mavlink_node_decoder PROPERTIES LABELS integration
      FIXTURES_REQUIRED "mavlink_npm;mavlink_frames"
      ENVIRONMENT "IRPOS_FIXTURE_DIR=${mavlink_js_dir}")
  else()
    message(FATAL_ERROR "node/npm not found (run scripts/install-deps.sh): the node-mavlink test needs them")
  endif()
endif()

# irpos-mavlink-bench: fix -> bytes on the wire, UDP and serial (docs/benchmarks.md).
if(IRPOS_BUILD_BENCH)
  add_executable(irpos-mavlink-bench bench/mavlink_bench.cpp)
  target_link_libraries(irpos-mavlink-bench PRIVATE irpos_mavlink irpos_dds CLI11::CLI11
    nlohmann_json::nlohmann_json irpos_warnings)
  target_compile_definitions(irpos-mavlink-bench PRIVATE
    IRPOS_LOOPBACK_PROFILE="${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml")
  add_dependencies(irpos-mavlink-bench irpos-mavlink)
  if(IRPOS_BUILD_TESTS)
    # Smoke test, not a timing: every sample must come back on both transports.
    add_test(NAME irpos_mavlink_bench_smoke
      COMMAND irpos-mavlink-bench --samples 100 --rate-hz 50)
    set_tests_properties(irpos_mavlink_bench_smoke PROPERTIES LABELS integration TIMEOUT 120
      PASS_REGULAR_EXPRESSION "\"samples\":(9[0-9]|100),\"transport\":\"udp\".*\"samples\":(9[0-9]|100),\"transport\":\"serial\"")
  endif()
endif()
