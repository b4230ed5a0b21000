# irpos_calib: chessboard camera calibration (detection with cornerSubPix, view selection, view-set
# checks, cv::calibrateCamera) into the vision::CameraModel the service reads. irpos-calibrate
# (service/tools/calibrate) is its command line.
add_library(irpos_calib src/board.cpp src/calibrate.cpp)
add_library(irpos::calib ALIAS irpos_calib)
target_include_directories(irpos_calib PUBLIC include)
target_link_libraries(irpos_calib
  PUBLIC irpos_vision opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_calib3d irpos_common irpos_warnings)

if(IRPOS_BUILD_TESTS)
  # Chessboard images rendered with a known camera: for the tests here and the CLI test's folder.
  add_library(irpos_calib_render STATIC src/render_board.cpp)
  target_include_directories(irpos_calib_render PUBLIC src)
  target_link_libraries(irpos_calib_render
    PUBLIC irpos_calib PRIVATE opencv_imgproc opencv_calib3d irpos_warnings)

  add_executable(irpos_calib_tests src/calibration_test.cpp)
  target_link_libraries(irpos_calib_tests
    PRIVATE irpos_calib irpos_calib_render irpos_test_support opencv_imgcodecs GTest::gtest_main
    irpos_warnings)
  gtest_discover_tests(irpos_calib_tests PROPERTIES LABELS unit)
endif()
