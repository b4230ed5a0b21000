# irpos_channels: the channel table shared by the dashboard's Foxglove WebSocket endpoint and the
# MCAP recorder (issue #18): topics, schemas and the functions that turn a fix, a status, the
# annotated JPEG or the site map into message bytes (CDR through the fastddsgen types, or JSON).
# No sockets, no files, no threads.
find_package(fastcdr REQUIRED)

add_library(irpos_channels src/channels.cpp src/schemas.cpp)
add_library(irpos::channels ALIAS irpos_channels)
target_include_directories(irpos_channels PUBLIC include)
target_link_libraries(irpos_channels
  PUBLIC irpos_vision irpos_body irpos_service_core
  PRIVATE irpos_dds irpos_dds_msgs fastcdr nlohmann_json::nlohmann_json irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_channels_tests src/channels_test.cpp)
  target_link_libraries(irpos_channels_tests PRIVATE irpos_channels irpos_dds_msgs fastcdr
    nlohmann_json::nlohmann_json GTest::gtest_main irpos_warnings)
  target_compile_definitions(irpos_channels_tests PRIVATE
    IRPOS_IDL_DIR="${PROJECT_SOURCE_DIR}/idl")
  gtest_discover_tests(irpos_channels_tests PROPERTIES LABELS unit)
endif()
