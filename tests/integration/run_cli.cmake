# Runs a command line tool and checks its exit code and output; a ctest command:
#   cmake -DEXE=<binary> -DARGS=<arg|arg|...> -DEXPECT_RC=<code>
#         [-DEXPECT_STDERR=<regex>] [-DREJECT_STDERR=<regex>] [-DEXPECT_JSON_SCENARIOS=<rows>]
#         -P run_cli.cmake
# ARGS is separated by '|' (a ';' would be split by add_test). EXPECT_JSON_SCENARIOS: stdout must
# parse as JSON with a "scenarios" array of that many objects, each with "name" and "frames".
cmake_minimum_required(VERSION 3.25)

if(NOT DEFINED EXE OR NOT DEFINED EXPECT_RC)
  message(FATAL_ERROR "run_cli.cmake: EXE and EXPECT_RC are required")
endif()
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND "${EXE}" ${args}
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "command: ${EXE} ${args}\nexit code: ${rc}\nstderr: ${err}")

if(NOT rc STREQUAL EXPECT_RC)
  message(FATAL_ERROR "expected exit code ${EXPECT_RC}, got '${rc}'\nstdout: ${out}")
endif()
if(DEFINED EXPECT_STDERR AND NOT err MATCHES "${EXPECT_STDERR}")
  message(FATAL_ERROR "stderr does not match '${EXPECT_STDERR}'")
endif()
if(DEFINED REJECT_STDERR AND err MATCHES "${REJECT_STDERR}")
  message(FATAL_ERROR "stderr matches '${REJECT_STDERR}', which it must not")
endif()
if(DEFINED EXPECT_JSON_SCENARIOS)
  # string(JSON) without ERROR_VARIABLE stops with an error on invalid JSON or a missing member.
  string(JSON type TYPE "${out}" scenarios)
  if(NOT type STREQUAL "ARRAY")
    message(FATAL_ERROR "'scenarios' is ${type}, not an array\nstdout: ${out}")
  endif()
  string(JSON n LENGTH "${out}" scenarios)
  if(NOT n EQUAL EXPECT_JSON_SCENARIOS)
    message(FATAL_ERROR "'scenarios' has ${n} rows, expected ${EXPECT_JSON_SCENARIOS}")
  endif()
  math(EXPR last "${n} - 1")
  foreach(i RANGE ${last})
    string(JSON name GET "${out}" scenarios ${i} name)
    string(JSON frames GET "${out}" scenarios ${i} frames)
    if(name STREQUAL "" OR frames LESS 1)
      message(FATAL_ERROR "row ${i}: name '${name}', frames '${frames}'")
    endif()
  endforeach()
  message(STATUS "JSON ok: ${n} scenario rows")
endif()
