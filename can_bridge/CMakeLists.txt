# CAN side of irpos: irpos.dbc (the layout), the C++ encoder (irpos_can_frames), the C99
# flight-controller decoder (fc/irpos_can.h), the bridge library (irpos_can_bridge: config,
# SocketCAN, failsafe, DDS link) and irpos-can-bridge, with their tests.
add_library(irpos_can_frames src/frames.cpp)
add_library(irpos::can_frames ALIAS irpos_can_frames)
target_include_directories(irpos_can_frames PUBLIC include)
target_link_libraries(irpos_can_frames PUBLIC irpos_vision PRIVATE irpos_warnings)

find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
add_library(irpos_can_bridge
  src/bridge.cpp
  src/can_log_socket.cpp
  src/config.cpp
  src/dds_link.cpp
  src/fix_slot.cpp
  src/socketcan.cpp
  src/trusted_writer.cpp)
add_library(irpos::can_bridge ALIAS irpos_can_bridge)
target_link_libraries(irpos_can_bridge
  PUBLIC irpos_can_frames irpos_dds irpos_dds_settings irpos_common
  PRIVATE CLI11::CLI11 irpos_yaml spdlog::spdlog irpos_warnings)

add_executable(irpos-can-bridge tools/bridge_main.cpp)
target_compile_definitions(irpos-can-bridge PRIVATE IRPOS_VERSION="${PROJECT_VERSION}")
target_link_libraries(irpos-can-bridge PRIVATE irpos_can_bridge irpos_common CLI11::CLI11 spdlog::spdlog
  irpos_warnings)
install(TARGETS irpos-can-bridge)  # cmake --install: <prefix>/bin (the Docker image, docker/)

if(IRPOS_BUILD_TESTS)
  # The C decoder is tested as C99, strictly, as a firmware author would compile it.
  enable_language(C)

  add_executable(irpos_can_frames_tests test/frames_test.cpp test/decoder_test.cpp)
  target_include_directories(irpos_can_frames_tests PRIVATE fc)
  target_link_libraries(irpos_can_frames_tests PRIVATE irpos_can_frames GTest::gtest_main
    irpos_warnings)
  gtest_discover_tests(irpos_can_frames_tests PROPERTIES LABELS unit)

  # Bridge logic without a kernel: fake socket, injected clock; config validation.
  add_executable(irpos_can_bridge_tests test/bridge_test.cpp test/config_test.cpp
    test/socketcan_test.cpp test/trusted_writer_test.cpp)
  target_link_libraries(irpos_can_bridge_tests PRIVATE irpos_can_bridge GTest::gtest_main
    irpos_warnings)
  target_compile_definitions(irpos_can_bridge_tests PRIVATE
    IRPOS_BRIDGE_YAML="${CMAKE_CURRENT_SOURCE_DIR}/irpos-can-bridge.yaml")
  gtest_discover_tests(irpos_can_bridge_tests PROPERTIES LABELS unit)

  # C99 program against the header, fed by the C++ encoder through a C shim.
  add_library(irpos_can_test_shim STATIC test/encode_shim.cpp)
  target_link_libraries(irpos_can_test_shim PRIVATE irpos_can_frames irpos_warnings)
  add_executable(irpos_can_c99_test test/decoder_c99_test.c)
  set_target_properties(irpos_can_c99_test PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
    C_EXTENSIONS OFF LINKER_LANGUAGE CXX)
  target_compile_options(irpos_can_c99_test PRIVATE -std=c99 -Wall -Wextra -pedantic -Werror)
  target_include_directories(irpos_can_c99_test PRIVATE fc test)
  target_link_libraries(irpos_can_c99_test PRIVATE irpos_can_test_shim irpos_can_frames)
  add_test(NAME can_decoder_c99 COMMAND irpos_can_c99_test)
  set_tests_properties(can_decoder_c99 PROPERTIES LABELS unit)

  # Independent check of irpos.dbc: the npm DBC parser `candied` decodes frames our encoder wrote.
  find_program(IRPOS_NODE node)
  find_program(IRPOS_NPM npm)
  add_executable(irpos-can-fixture tools/can_fixture.cpp)
  target_link_libraries(irpos-can-fixture PRIVATE irpos_can_frames nlohmann_json::nlohmann_json
    irpos_warnings)
  if(IRPOS_NODE AND IRPOS_NPM)
    # Copied to the build tree so node_modules never lands in the sources.
    set(dbc_dir ${CMAKE_CURRENT_BINARY_DIR}/test-dbc)
    foreach(f package.json package-lock.json dbc.test.mjs crc8.mjs)
      configure_file(test-dbc/${f} ${dbc_dir}/${f} COPYONLY)
    endforeach()
    add_test(NAME can_dbc_npm_ci COMMAND ${IRPOS_NPM} ci --no-audit --no-fund
      WORKING_DIRECTORY ${dbc_dir})
    add_test(NAME can_dbc_fixture COMMAND irpos-can-fixture ${dbc_dir}/frames.json)
    add_test(NAME can_dbc_candied COMMAND ${IRPOS_NODE} --test dbc.test.mjs
      WORKING_DIRECTORY ${dbc_dir})
    set_tests_properties(can_dbc_npm_ci PROPERTIES LABELS integration FIXTURES_SETUP can_dbc_npm
      RESOURCE_LOCK can_dbc_npm)
    set_tests_properties(can_dbc_fixture PROPERTIES LABELS integration
      FIXTURES_SETUP can_dbc_frames)
    set_tests_properties(can_dbc_candied PROPERTIES LABELS integration
      FIXTURES_REQUIRED "can_dbc_npm;can_dbc_frames"
      ENVIRONMENT "IRPOS_DBC=${CMAKE_CURRENT_SOURCE_DIR}/irpos.dbc;IRPOS_FRAMES=${dbc_dir}/frames.json;IRPOS_README=${CMAKE_CURRENT_SOURCE_DIR}/README.md")
  else()
    # A missing runtime must not silently drop a test: scripts/install-deps.sh brings node and npm.
    message(FATAL_ERROR "node/npm not found (run scripts/install-deps.sh): the candied DBC test needs them")
  endif()
endif()
