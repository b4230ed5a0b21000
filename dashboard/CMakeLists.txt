# irpos_dashboard: the Boost.Beast HTTP/WebSocket server (no DDS, no runtime); irpos_dashboard_sink:
# its FixSink adapter for irpos-service. The page itself is web/ (served as it is).
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

add_library(irpos_dashboard
  src/dashboard.cpp
  src/state.cpp
  src/listener.cpp
  src/http_session.cpp
  src/ws_session.cpp
  src/foxglove_session.cpp
  src/foxglove_protocol.cpp
  src/mjpeg_session.cpp
  src/responses.cpp
  src/request_check.cpp
  src/host_check.cpp
  src/tls.cpp
  src/connection_table.cpp
  src/frame_hub.cpp
  src/annotator.cpp
  src/static_files.cpp
  src/messages.cpp
  src/metrics.cpp)
add_library(irpos::dashboard ALIAS irpos_dashboard)
target_include_directories(irpos_dashboard PUBLIC include)
target_link_libraries(irpos_dashboard
  PUBLIC irpos_service_core irpos_vision irpos_channels opencv_core Eigen3::Eigen
  Boost::headers  # request_check.hpp: Beast's request type
  PRIVATE OpenSSL::SSL OpenSSL::Crypto Threads::Threads spdlog::spdlog nlohmann_json::nlohmann_json
  opencv_imgproc opencv_imgcodecs irpos_warnings)
# The source tree's page, used when there is no installed share folder (see defaultWebRoot()).
target_compile_definitions(irpos_dashboard PRIVATE
  IRPOS_DASHBOARD_WEB_ROOT="${CMAKE_CURRENT_SOURCE_DIR}/web"
  BOOST_ASIO_NO_DEPRECATED)

# recording_channels.cpp: the MCAP recording's rows (--record-mcap) from the shared channel table,
# with the dashboard's own JSON and annotated JPEG.
add_library(irpos_dashboard_sink src/dashboard_sink.cpp src/recording_channels.cpp)
target_link_libraries(irpos_dashboard_sink
  PUBLIC irpos_dashboard irpos_service_runtime irpos_channels
  PRIVATE opencv_imgcodecs irpos_warnings)

install(DIRECTORY web/ DESTINATION share/irpos/dashboard/web
  PATTERN "package*.json" EXCLUDE PATTERN "*.sh" EXCLUDE)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_dashboard_tests
    src/static_files_test.cpp
    src/messages_test.cpp
    src/foxglove_protocol_test.cpp
    src/server_foxglove_test.cpp
    src/metrics_test.cpp
    src/annotator_test.cpp
    src/server_test.cpp
    src/server_limits_test.cpp
    src/server_hostile_test.cpp
    src/fd_limit_test.cpp
    src/request_check_test.cpp
    src/host_check_test.cpp
    src/server_host_test.cpp
    src/server_tls_test.cpp
    src/connection_table_test.cpp)
  target_link_libraries(irpos_dashboard_tests PRIVATE
    irpos_dashboard irpos_dds_msgs fastcdr Boost::headers Threads::Threads
    nlohmann_json::nlohmann_json opencv_imgcodecs opencv_imgproc OpenSSL::SSL OpenSSL::Crypto GTest::gtest_main irpos_warnings)
  target_compile_definitions(irpos_dashboard_tests PRIVATE
    IRPOS_KEYSTORE_TOOL="${PROJECT_SOURCE_DIR}/scripts/irpos-keystore")
  gtest_discover_tests(irpos_dashboard_tests PROPERTIES LABELS unit TIMEOUT 60)
endif()
