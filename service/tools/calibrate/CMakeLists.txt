# irpos-calibrate: chessboard calibration from a folder or a live source (irpos_calib).
find_package(spdlog REQUIRED)
add_executable(irpos-calibrate main.cpp)
target_link_libraries(irpos-calibrate
  PRIVATE irpos_calib irpos_service_core irpos_tool_progress opencv_imgcodecs CLI11::CLI11
  spdlog::spdlog irpos_warnings)
# GCC 12's false "potential null pointer dereference" in CLI11's inlined helpers (see tools/sim).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  set_source_files_properties(main.cpp PROPERTIES COMPILE_OPTIONS -Wno-null-dereference)
endif()
install(TARGETS irpos-calibrate)  # cmake --install: <prefix>/bin

if(IRPOS_BUILD_TESTS)
  # Rendered chessboard folders for the command-line tests, written at test time.
  add_executable(irpos-calib-render-views render_views.cpp)
  target_link_libraries(irpos-calib-render-views
    PRIVATE irpos_calib_render irpos_replay opencv_imgcodecs irpos_warnings)

  set(render $<TARGET_FILE:irpos-calib-render-views>)
  set(calibrate $<TARGET_FILE:irpos-calibrate>)
  set(check ${CMAKE_CURRENT_SOURCE_DIR}/run_calibrate_cli.cmake)
  set(work ${CMAKE_CURRENT_BINARY_DIR}/cli_test)
  # name | kind of views | --replay for a dir: source | irpos-calibrate arguments | rc | regex
  set(cases
    "good_folder|good||-i|@DIR@|-o|@DIR@.yaml|0|RMS reprojection error: 0\\.[0-4]"
    "good_live_replay|good|--replay|-s|dir:@DIR@|-o|@DIR@.yaml|--interval-s|0|--views|12|0|view 12/12"
    "degenerate_folder|parallel||-i|@DIR@|-o|@DIR@.yaml|--min-coverage|0|3|nearly the same orientation"
    "few_views|few||-i|@DIR@|-o|@DIR@.yaml|3|only 5 view\\(s\\)"
    "bad_board|good||-i|@DIR@|-o|@DIR@.yaml|-b|9by6|2|board size '9by6'"
    "missing_folder|good||-i|@DIR@/nope|-o|@DIR@.yaml|2|'.*/nope' does not exist")
  foreach(case IN LISTS cases)
    string(REPLACE "|" ";" parts "${case}")
    list(POP_FRONT parts name kind replay)
    list(POP_BACK parts regex rc)
    string(REPLACE ";" "|" args "${parts}")
    add_test(NAME irpos_calibrate_cli_${name}
      COMMAND ${CMAKE_COMMAND} -DRENDER=${render} -DCALIBRATE=${calibrate} -DDIR=${work}/${name}
        -DKIND=${kind} -DREPLAY=${replay} "-DARGS=${args}" -DEXPECT_RC=${rc}
        "-DEXPECT_OUTPUT=${regex}" -P ${check})
    set_tests_properties(irpos_calibrate_cli_${name} PROPERTIES LABELS integration TIMEOUT 120)
  endforeach()
endif()
