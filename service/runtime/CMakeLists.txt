# irpos_service_runtime: the service's threads (capture -> latest-frame slot -> vision -> sink,
# status tick), the DDS sink that irpos-service plugs in, and the recorder sink (--record, and
# --record-mcap with the MCAP writer).
find_package(spdlog REQUIRED)
# The learned photometry's file, on its own: the integration tests keep their installation's
# model in it without linking the service's threads and DDS.
add_library(irpos_photometry_store src/photometry_store.cpp)
target_include_directories(irpos_photometry_store PUBLIC include)
target_link_libraries(irpos_photometry_store PUBLIC irpos_vision
  PRIVATE nlohmann_json::nlohmann_json irpos_warnings)

add_library(irpos_service_runtime src/service.cpp src/attitude_feed.cpp src/dds_sink.cpp
  src/recorder_sink.cpp src/mcap_recording.cpp)
target_include_directories(irpos_service_runtime PUBLIC include)
target_link_libraries(irpos_service_runtime
  PUBLIC irpos_service_core irpos_vision irpos_dds irpos_photometry_store irpos_mcap
  PRIVATE irpos_replay spdlog::spdlog irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_runtime_tests src/service_test.cpp src/attitude_feed_test.cpp
    src/recorder_sink_test.cpp src/mcap_recording_test.cpp src/photometry_store_test.cpp)
  target_link_libraries(irpos_runtime_tests
    PRIVATE irpos_service_runtime irpos_replay irpos_sim irpos_test_support spdlog::spdlog GTest::gtest_main
    irpos_warnings)
  target_compile_definitions(irpos_runtime_tests PRIVATE
    IRPOS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  gtest_discover_tests(irpos_runtime_tests PROPERTIES LABELS unit)
endif()
