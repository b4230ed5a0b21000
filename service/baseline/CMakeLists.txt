# irpos_baseline: the paper's plain OpenCV chain (and a SimpleBlobDetector variant), measured
# against the vision core by irpos-bench and irpos-eval --pipeline. Not used by the service.
add_library(irpos_baseline src/paper_chain.cpp)
target_include_directories(irpos_baseline PUBLIC include)
target_link_libraries(irpos_baseline
  PUBLIC irpos_vision opencv_core opencv_features2d
  PRIVATE opencv_imgproc opencv_calib3d irpos_warnings)
