# irpos_common: the small helpers every binary shares (clocks, the one percentile, the reopen
# backoff, exit codes, the ROS name rule). Depends on nothing of ours.
add_library(irpos_common src/backoff.cpp src/percentile.cpp src/ros_name.cpp)
add_library(irpos::common ALIAS irpos_common)
target_include_directories(irpos_common PUBLIC include)
target_link_libraries(irpos_common PRIVATE irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_common_tests src/backoff_test.cpp src/percentile_test.cpp
    src/ros_name_test.cpp)
  target_link_libraries(irpos_common_tests PRIVATE irpos_common GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_common_tests PROPERTIES LABELS unit)
endif()
