find_package(spdlog REQUIRED)
add_executable(irpos-service main.cpp)
target_compile_definitions(irpos-service PRIVATE IRPOS_VERSION="${PROJECT_VERSION}")
target_link_libraries(irpos-service
  PRIVATE irpos_service_runtime irpos_service_core irpos_dds CLI11::CLI11 spdlog::spdlog
  irpos_warnings)
