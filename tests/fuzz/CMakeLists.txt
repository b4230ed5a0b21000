# libFuzzer targets for every parser that reads outside input (docs/fuzzing.md). With
# IRPOS_FUZZ=ON (Clang; cmake/Sanitizers.cmake instruments the whole build): scripts/fuzz.sh
# builds just these targets and the libraries they need in build-asan/, the folder of the
# ASan + UBSan test run (scripts/configure-clang.sh). Seed corpora: tests/fuzz/corpus/<target>/
# (small, in the repo; every crash found is kept there, minimised, as a regression input).
# In an ordinary test build (IRPOS_BUILD_TESTS, any compiler) the same sources are linked with
# replay_main.cpp instead of libFuzzer, and the test fuzz_corpus.<target> replays the committed
# corpus once: every CI run sees the regression inputs, with or without clang.
find_package(Boost 1.74 REQUIRED)
enable_language(C)

set(IRPOS_FUZZ_TARGETS "" CACHE INTERNAL "the libFuzzer targets")
function(irpos_fuzz_target name)
  if(IRPOS_FUZZ)
    add_executable(${name} ${ARGN})
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${ARGN} replay_main.cpp)
    add_test(NAME fuzz_corpus.${name}
      COMMAND ${name} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_corpus.${name} PROPERTIES LABELS unit TIMEOUT 120)
  endif()
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
  set(IRPOS_FUZZ_TARGETS ${IRPOS_FUZZ_TARGETS} ${name} CACHE INTERNAL "the libFuzzer targets")
endfunction()

# Replay folders: frames.csv, fixes.csv.
irpos_fuzz_target(fuzz_frames_csv fuzz_frames_csv.cpp)
target_link_libraries(fuzz_frames_csv PRIVATE irpos_replay irpos_warnings)
irpos_fuzz_target(fuzz_fixes_csv fuzz_fixes_csv.cpp)
target_link_libraries(fuzz_fixes_csv PRIVATE irpos_replay irpos_warnings)

# Calibration: OpenCV YAML/JSON/XML and ROS camera_info, through vision::loadCameraModel.
irpos_fuzz_target(fuzz_calibration fuzz_calibration.cpp)
target_link_libraries(fuzz_calibration PRIVATE irpos_vision irpos_warnings)

# The configs. The bridge's is compiled from its sources (config.cpp and the ROS name rules in
# topics.cpp) so that this build does not need Fast DDS and the generated types.
irpos_fuzz_target(fuzz_service_config fuzz_service_config.cpp)
target_link_libraries(fuzz_service_config PRIVATE irpos_service_core irpos_warnings)
irpos_fuzz_target(fuzz_bridge_config fuzz_bridge_config.cpp
  ${PROJECT_SOURCE_DIR}/can_bridge/src/config.cpp ${PROJECT_SOURCE_DIR}/service/dds/src/topics.cpp)
target_include_directories(fuzz_bridge_config PRIVATE ${PROJECT_SOURCE_DIR}/service/dds/include)
target_link_libraries(fuzz_bridge_config PRIVATE irpos_can_frames irpos_yaml irpos_common irpos_dds_settings CLI11::CLI11
  irpos_warnings)

# The dashboard: the request check without a socket (dashboard::decide), and the server over
# loopback (HTTP and WebSocket sessions).
irpos_fuzz_target(fuzz_dashboard_request fuzz_dashboard_request.cpp)
target_link_libraries(fuzz_dashboard_request PRIVATE irpos_dashboard irpos_warnings)
irpos_fuzz_target(fuzz_dashboard_server fuzz_dashboard_server.cpp)
target_link_libraries(fuzz_dashboard_server PRIVATE irpos_dashboard irpos_warnings)
# What a Foxglove client sends /foxglove: the subprotocol offer and the subscribe/unsubscribe
# messages applied to one client's subscription table (irpos/dashboard/foxglove_protocol.hpp).
irpos_fuzz_target(fuzz_foxglove_protocol fuzz_foxglove_protocol.cpp)
target_link_libraries(fuzz_foxglove_protocol PRIVATE irpos_dashboard irpos_warnings)

# The flight controller's C99 decoder, as C99.
irpos_fuzz_target(fuzz_fc_decoder fuzz_fc_decoder.c)
set_target_properties(fuzz_fc_decoder PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON
  C_EXTENSIONS OFF)
target_compile_options(fuzz_fc_decoder PRIVATE -Wall -Wextra -pedantic)
target_include_directories(fuzz_fc_decoder PRIVATE ${PROJECT_SOURCE_DIR}/can_bridge/fc)

# irpos-mavlink's MAVLink parser and the link acting on what it parses.
irpos_fuzz_target(fuzz_mavlink_parser fuzz_mavlink_parser.cpp)
target_link_libraries(fuzz_mavlink_parser PRIVATE irpos_mavlink irpos_warnings)

# irpos-mavlink's DroneCAN receive path: service identifiers, the Targetted reassembler and
# message (what DroneCanTransport::read does with each frame).
irpos_fuzz_target(fuzz_dronecan fuzz_dronecan.cpp)
target_link_libraries(fuzz_dronecan PRIVATE irpos_mavlink irpos_warnings)

# The site map (--site FILE): app::parseSiteMap.
irpos_fuzz_target(fuzz_site_map fuzz_site_map.cpp)
target_link_libraries(fuzz_site_map PRIVATE irpos_service_core irpos_warnings)

# irpos-mavlink's config, compiled from its source (as the bridge's: no Fast DDS needed).
irpos_fuzz_target(fuzz_mavlink_config fuzz_mavlink_config.cpp
  ${PROJECT_SOURCE_DIR}/mavlink/app/config.cpp ${PROJECT_SOURCE_DIR}/mavlink/app/transports.cpp
  ${PROJECT_SOURCE_DIR}/mavlink/app/udp_link.cpp ${PROJECT_SOURCE_DIR}/mavlink/app/serial_link.cpp
  ${PROJECT_SOURCE_DIR}/mavlink/app/dronecan_link.cpp)
target_include_directories(fuzz_mavlink_config PRIVATE ${PROJECT_SOURCE_DIR}/mavlink/app
  ${PROJECT_SOURCE_DIR}/service/dds/include)
target_link_libraries(fuzz_mavlink_config PRIVATE irpos_mavlink irpos_yaml irpos_common
  irpos_dds_settings CLI11::CLI11 irpos_warnings)

# Every target above (scripts/fuzz.sh builds them by name; this is for building all at once).
add_custom_target(irpos_fuzz DEPENDS ${IRPOS_FUZZ_TARGETS})
