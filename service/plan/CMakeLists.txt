# irpos_plan: where over a flight area a fix is possible (issue #16's planning tool, irpos-site).
# Pure geometry over a site map and a camera model: no rendering, no pipeline, no I/O.
add_library(irpos_plan src/coverage.cpp)
add_library(irpos::plan ALIAS irpos_plan)
target_include_directories(irpos_plan PUBLIC include)
target_link_libraries(irpos_plan PUBLIC irpos_vision opencv_core opencv_imgproc Eigen3::Eigen
  PRIVATE irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_plan_tests src/coverage_test.cpp)
  target_link_libraries(irpos_plan_tests PRIVATE irpos_plan GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_plan_tests PROPERTIES LABELS unit)
endif()
