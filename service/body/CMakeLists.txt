# irpos_body: the vehicle, not the camera (issue #14). Pure math over vision::Fix, no DDS and no
# I/O: the camera mounting (body_from_camera), the body pose and its covariance, a
# constant-velocity Kalman filter for the body velocity with its restarts (reset_counter), the
# 0..100 quality, and the ENU/FLU -> NED/FRD conversion the PX4 output uses.
add_library(irpos_body
  src/mounting.cpp
  src/body_pose.cpp
  src/velocity_filter.cpp
  src/quality.cpp
  src/ned.cpp
  src/estimator.cpp)
add_library(irpos::body ALIAS irpos_body)
target_include_directories(irpos_body PUBLIC include)
target_link_libraries(irpos_body PUBLIC irpos_vision Eigen3::Eigen PRIVATE irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_body_tests
    src/mounting_test.cpp
    src/body_pose_test.cpp
    src/velocity_filter_test.cpp
    src/quality_test.cpp
    src/ned_test.cpp
    src/estimator_test.cpp)
  target_link_libraries(irpos_body_tests PRIVATE irpos_body GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_body_tests PROPERTIES LABELS unit)
endif()
