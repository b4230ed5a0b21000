# irpos-bench: Google Benchmark, all figures in one run on the same frames.
find_package(benchmark REQUIRED)
find_package(spdlog REQUIRED)
add_executable(irpos-bench bench.cpp)
target_link_libraries(irpos-bench
  PRIVATE irpos_vision irpos_sim irpos_baseline benchmark::benchmark opencv_imgproc
  opencv_calib3d irpos_dashboard_sink irpos_channels irpos_service_runtime irpos_mcap spdlog::spdlog
  irpos_warnings)
install(TARGETS irpos-bench)  # cmake --install: <prefix>/bin (the Docker image, docker/)
