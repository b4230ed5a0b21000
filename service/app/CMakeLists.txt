# irpos_service_core: what irpos-service is wired from (config, frame sources, latest-frame slot,
# stats). No DDS, no HTTP here.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs videoio)
find_package(yaml-cpp REQUIRED)
find_package(spdlog REQUIRED)

add_library(irpos_service_core
  src/config.cpp
  src/validate.cpp
  src/site_map.cpp
  src/source_registry.cpp
  src/sim_source.cpp
  src/dir_source.cpp
  src/file_source.cpp
  src/v4l2_source.cpp
  src/gst_source.cpp
  src/capture_source.cpp
  src/reconnecting_source.cpp
  src/frame_slot.cpp
  src/stats.cpp
  src/cli.cpp)
add_library(irpos::service_core ALIAS irpos_service_core)
target_include_directories(irpos_service_core PUBLIC include)
target_link_libraries(irpos_service_core
  PUBLIC irpos_vision irpos_body irpos_replay irpos_common irpos_dds_settings opencv_core
  Eigen3::Eigen
  PRIVATE irpos_sim irpos_yaml opencv_imgproc opencv_imgcodecs opencv_videoio spdlog::spdlog
  CLI11::CLI11 irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_app_tests
    src/config_test.cpp
    src/config_hostile_test.cpp
    src/config_body_test.cpp
    src/site_map_test.cpp
    src/source_test.cpp
    src/frame_slot_test.cpp
    src/stats_test.cpp)
  target_link_libraries(irpos_app_tests
    PRIVATE irpos_service_core irpos_sim irpos_replay irpos_test_support opencv_imgcodecs opencv_videoio
    CLI11::CLI11
    GTest::gtest_main irpos_warnings)
  target_compile_definitions(irpos_app_tests PRIVATE
    IRPOS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
    IRPOS_APP_EXAMPLE_YAML="${CMAKE_CURRENT_SOURCE_DIR}/irpos.yaml"
    IRPOS_README="${PROJECT_SOURCE_DIR}/README.md")
  gtest_discover_tests(irpos_app_tests PROPERTIES LABELS unit)
endif()
