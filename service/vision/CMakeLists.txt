add_library(irpos_vision
  src/camera_model.cpp
  src/threshold.cpp
  src/blobs.cpp
  src/triplet.cpp
  src/resection.cpp
  src/plausibility.cpp
  src/evidence.cpp
  src/photometry.cpp
  src/stray_map.cpp
  src/pipeline.cpp
  src/pipeline_solve.cpp
  src/pipeline_neighbours.cpp
  src/site.cpp
  src/joint.cpp
  src/vision_config.cpp)
add_library(irpos::vision ALIAS irpos_vision)
target_include_directories(irpos_vision PUBLIC include)
target_link_libraries(irpos_vision
  PUBLIC opencv_core opencv_imgproc opencv_calib3d Eigen3::Eigen
  PRIVATE irpos_common irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_vision_tests
    src/camera_model_test.cpp
    src/threshold_test.cpp
    src/blobs_test.cpp
    src/triplet_test.cpp
    src/resection_test.cpp
    src/plausibility_test.cpp
    src/evidence_test.cpp
    src/photometry_test.cpp
    src/stray_map_test.cpp
    src/pipeline_test.cpp
    src/site_test.cpp
    src/joint_test.cpp)
  target_link_libraries(irpos_vision_tests PRIVATE irpos_vision GTest::gtest_main irpos_warnings)
  target_compile_definitions(irpos_vision_tests PRIVATE
    IRPOS_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data")
  gtest_discover_tests(irpos_vision_tests PROPERTIES LABELS unit)
endif()
