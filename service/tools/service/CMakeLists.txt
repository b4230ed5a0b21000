find_package(spdlog REQUIRED)
# irpos_service_sinks: irpos-service's outputs besides DDS, one row each (sinks.hpp): the
# dashboard, --record, --record-mcap. A library so that the table is tested without the binary.
add_library(irpos_service_sinks sinks.cpp dashboard_sink_row.cpp record_sink_row.cpp
  mcap_sink_row.cpp)
target_include_directories(irpos_service_sinks PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irpos_service_sinks
  PUBLIC irpos_service_runtime irpos_service_core irpos_dds
  PRIVATE irpos_dashboard_sink irpos_common spdlog::spdlog irpos_warnings)

add_executable(irpos-service main.cpp)
target_compile_definitions(irpos-service PRIVATE IRPOS_VERSION="${PROJECT_VERSION}")
target_link_libraries(irpos-service
  PRIVATE irpos_service_sinks irpos_service_runtime irpos_service_core irpos_dds irpos_channels
  irpos_common
  CLI11::CLI11 spdlog::spdlog irpos_warnings)
install(TARGETS irpos-service)  # cmake --install: <prefix>/bin (the Docker image, docker/)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_service_sinks_tests sinks_test.cpp)
  target_link_libraries(irpos_service_sinks_tests
    PRIVATE irpos_service_sinks irpos_test_support GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_service_sinks_tests PROPERTIES LABELS unit)
endif()
