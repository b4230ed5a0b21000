# irpos-latency-bench: capture -> DDS receive latency across processes (docs/benchmarks.md).
add_executable(irpos-latency-bench main.cpp udp_floor.cpp)
target_link_libraries(irpos-latency-bench
  PRIVATE irpos_service_runtime irpos_service_core irpos_dds CLI11::CLI11
  nlohmann_json::nlohmann_json irpos_warnings)
install(TARGETS irpos-latency-bench)  # cmake --install: <prefix>/bin (the Docker image, docker/)
# It runs irpos-service from its own directory by default.
add_dependencies(irpos-latency-bench irpos-service)
target_compile_definitions(irpos-latency-bench PRIVATE
  IRPOS_LOOPBACK_PROFILE="${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml"
  IRPOS_LOOPBACK_SHM_PROFILE="${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback-shm.xml")
