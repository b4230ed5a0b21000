find_package(spdlog REQUIRED)
add_executable(irpos-site main.cpp)
target_link_libraries(irpos-site PRIVATE irpos_plan irpos_service_core irpos_sim irpos_common
  opencv_imgcodecs CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog irpos_warnings)
install(TARGETS irpos-site)  # cmake --install: <prefix>/bin (the Docker image, docker/)
# GCC 12 reports a false "potential null pointer dereference" inside CLI11's inlined string
# helpers (as irpos-sim's main.cpp).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()

if(IRPOS_BUILD_TESTS)
  # The hall's four sets: a PNG of the hall's size is written and the figures printed; bad input
  # exits 2 naming the option.
  add_test(NAME irpos_site_cli_hall
    COMMAND sh -c "$<TARGET_FILE:irpos-site> --scenario hall --cell-m 1 --heading-step-deg 30 --png ${CMAKE_CURRENT_BINARY_DIR}/hall_coverage.png --json | grep -q '\"possible_percent\"' && test -s ${CMAKE_CURRENT_BINARY_DIR}/hall_coverage.png")
  add_test(NAME irpos_site_cli_bad_args
    COMMAND sh -c "$<TARGET_FILE:irpos-site> --scenario nope 2>&1 | grep -q 'scenario: .nope. is no site scenario' && { $<TARGET_FILE:irpos-site> --scenario hall --cell-m 0; test $? -eq 2; }")
  set_tests_properties(irpos_site_cli_hall irpos_site_cli_bad_args PROPERTIES LABELS unit)
endif()
