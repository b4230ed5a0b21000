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

# Smoke test, not a timing: a short run of both rates (series, floor) must collect every sample
# of each (the JSON line says "samples":300 only then). Figures: docs/benchmarks.md.
if(IRPOS_BUILD_TESTS)
  add_test(NAME irpos_latency_bench_smoke
    COMMAND $<TARGET_FILE:irpos-latency-bench> --rate both --samples 300
      --series ${CMAKE_CURRENT_BINARY_DIR}/smoke_series.csv)
  set_tests_properties(irpos_latency_bench_smoke PROPERTIES LABELS integration TIMEOUT 120
    RUN_SERIAL TRUE
    PASS_REGULAR_EXPRESSION "\"rate\":\"60fps\",\"samples\":300,.*\"udp_floor\".*\"rate\":\"flat_out\",\"samples\":300,")
endif()
