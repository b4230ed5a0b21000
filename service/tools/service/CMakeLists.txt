find_package(spdlog REQUIRED)
add_executable(irpos-service main.cpp)
target_compile_definitions(irpos-service PRIVATE IRPOS_VERSION="${PROJECT_VERSION}")
target_link_libraries(irpos-service
  PRIVATE irpos_service_runtime irpos_service_core irpos_dds irpos_dashboard_sink irpos_common
  CLI11::CLI11 spdlog::spdlog irpos_warnings)
install(TARGETS irpos-service)  # cmake --install: <prefix>/bin (the Docker image, docker/)
