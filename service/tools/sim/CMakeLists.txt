add_executable(irpos-sim main.cpp)
target_link_libraries(irpos-sim PRIVATE irpos_sim irpos_replay CLI11::CLI11 irpos_warnings)
install(TARGETS irpos-sim)  # cmake --install: <prefix>/bin (the Docker image, docker/)
# GCC 12 reports a false "potential null pointer dereference" inside CLI11's inlined string
# helpers; source-level options come after the target's, so this overrides irpos_warnings here.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()

if(IRPOS_BUILD_TESTS)
  # Command-line behaviour: --help works, bad arguments exit with 2.
  add_test(NAME irpos_sim_cli_help COMMAND irpos-sim --help)
  add_test(NAME irpos_sim_cli_bad_args
    COMMAND sh -c "$<TARGET_FILE:irpos-sim> --scenario nope --out /tmp/x; test $? -eq 2")
  set_tests_properties(irpos_sim_cli_help irpos_sim_cli_bad_args PROPERTIES LABELS unit)
endif()
