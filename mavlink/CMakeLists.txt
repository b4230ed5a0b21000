# MAVLink external vision: irpos_mavlink (framing, messages, ENU -> NED, TIMESYNC, the link core,
# UDP and serial transports, config; no DDS), irpos-mavlink (DDS body estimate -> MAVLink), its
# tests and the node-mavlink check.
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
add_library(irpos_mavlink
  src/body_slot.cpp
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
  PUBLIC irpos_common Eigen3::Eigen
  PRIVATE spdlog::spdlog irpos_warnings)

# The binary's side: config (YAML, CLI, DDS settings) and the DDS body reader.
add_library(irpos_mavlink_app STATIC app/config.cpp app/dds_body.cpp)
target_include_directories(irpos_mavlink_app PUBLIC app)
target_link_libraries(irpos_mavlink_app
  PUBLIC irpos_mavlink irpos_dds irpos_dds_security
  PRIVATE CLI11::CLI11 irpos_yaml spdlog::spdlog irpos_warnings)

add_executable(irpos-mavlink tools/mavlink_main.cpp)
target_compile_definitions(irpos-mavlink PRIVATE IRPOS_VERSION="${PROJECT_VERSION}")
target_link_libraries(irpos-mavlink PRIVATE irpos_mavlink_app irpos_common CLI11::CLI11
  spdlog::spdlog nlohmann_json::nlohmann_json irpos_warnings)
install(TARGETS irpos-mavlink)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_mavlink_tests
    src/frame_test.cpp
    src/link_test.cpp
    src/ned_test.cpp
    src/timesync_test.cpp
    src/transport_test.cpp)
  target_link_libraries(irpos_mavlink_tests PRIVATE irpos_mavlink GTest::gtest_main
    irpos_warnings)
  gtest_discover_tests(irpos_mavlink_tests PROPERTIES LABELS unit TIMEOUT 60)
endif()
