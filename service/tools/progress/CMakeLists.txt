# Progress lines on stderr for the offline tools (irpos-eval, irpos-calibrate).
add_library(irpos_tool_progress progress.cpp)
target_include_directories(irpos_tool_progress PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irpos_tool_progress PRIVATE irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_tool_progress_tests progress_test.cpp)
  target_link_libraries(irpos_tool_progress_tests
    PRIVATE irpos_tool_progress GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_tool_progress_tests PROPERTIES LABELS unit)
endif()
