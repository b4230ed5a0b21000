# irpos_dashboard: the Boost.Beast HTTP/WebSocket server (no DDS, no runtime); irpos_dashboard_sink:
# its FixSink adapter for irpos-service. The page itself is web/ (served as it is).
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
find_package(spdlog REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs)

# The frames and messages without the server (no Boost): the annotated-JPEG hub and its encoder
# thread, the JSON messages and the counters. A library of its own so that the TSan run
# (scripts/sanitize.sh) can build the hub's test without the Beast sessions.
add_library(irpos_dashboard_frames
  src/frame_hub.cpp
  src/annotator.cpp
  src/messages.cpp
  src/metrics.cpp)
target_include_directories(irpos_dashboard_frames PUBLIC include)
target_link_libraries(irpos_dashboard_frames
  PUBLIC irpos_service_core irpos_vision irpos_channels opencv_core Eigen3::Eigen
  PRIVATE Threads::Threads spdlog::spdlog nlohmann_json::nlohmann_json opencv_imgproc
  opencv_imgcodecs irpos_warnings)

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
  src/static_files.cpp)
add_library(irpos::dashboard ALIAS irpos_dashboard)
target_include_directories(irpos_dashboard PUBLIC include)
target_link_libraries(irpos_dashboard
  PUBLIC irpos_dashboard_frames irpos_service_core irpos_vision irpos_channels opencv_core
  Eigen3::Eigen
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
  # One test in a ctest entry of its own, for its environment: a dashboard with no file
  # descriptor left, where UBSan's vptr check cannot work (it needs a pipe() for every vtable it
  # has not seen yet, and says "invalid vptr" on a live object when there is none);
  # tests/sanitizers/ubsan_fd_limit.supp turns that one check off for this test only (it names
  # the reason). The other UBSan checks and ASan stay on; the same sessions and connection table
  # keep the vptr check in every other dashboard test.
  set(fd_limit_test DashboardFdLimit.OutOfDescriptorsTheAcceptLoopBacksOffAndRecovers)
  # gtest runs nothing and passes when --gtest_filter matches no test: a renamed test must not
  # turn this entry into one that cannot fail.
  # (Read at configure time; an edit of the file configures again.)
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS src/fd_limit_test.cpp)
  file(READ src/fd_limit_test.cpp fd_limit_source)
  string(REPLACE "." ", " fd_limit_macro_args "${fd_limit_test}")
  string(FIND "${fd_limit_source}" "TEST(${fd_limit_macro_args})" fd_limit_found)
  if(fd_limit_found LESS 0)
    message(FATAL_ERROR "dashboard/src/fd_limit_test.cpp has no test ${fd_limit_test}: rename it "
      "in dashboard/CMakeLists.txt too")
  endif()
  gtest_discover_tests(irpos_dashboard_tests TEST_FILTER "-${fd_limit_test}"
    PROPERTIES LABELS unit TIMEOUT 60)
  add_test(NAME ${fd_limit_test} COMMAND irpos_dashboard_tests --gtest_filter=${fd_limit_test})
  set_tests_properties(${fd_limit_test} PROPERTIES LABELS unit TIMEOUT 60
    ENVIRONMENT_MODIFICATION
    "UBSAN_OPTIONS=string_append::suppressions=${PROJECT_SOURCE_DIR}/tests/sanitizers/ubsan_fd_limit.supp")
  # The frame hub alone, without the server: its threads under TSan (scripts/sanitize.sh) for
  # the cost of four small objects, not the dashboard's Beast sessions.
  add_executable(irpos_frame_hub_tests src/frame_hub_test.cpp)
  target_link_libraries(irpos_frame_hub_tests PRIVATE
    irpos_dashboard_frames Threads::Threads GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_frame_hub_tests PROPERTIES LABELS unit TIMEOUT 60)
endif()
