# run_cli.cmake for irpos-service, whose log (spdlog) goes to stdout: checks the exit code and
# that stdout + stderr match a regex. A ctest command:
#   cmake -DEXE=<binary> -DARGS=<arg|arg|...> -DEXPECT_RC=<code> [-DEXPECT_OUTPUT=<regex>]
#         -P run_service_cli.cmake
# ARGS is separated by '|' (a ';' would be split by add_test). The process gets 20 s at most.
cmake_minimum_required(VERSION 3.22)

if(NOT DEFINED EXE OR NOT DEFINED EXPECT_RC)
  message(FATAL_ERROR "run_service_cli.cmake: EXE and EXPECT_RC are required")
endif()
string(REPLACE "|" ";" args "${ARGS}")
execute_process(COMMAND "${EXE}" ${args} TIMEOUT 20
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
message(STATUS "command: ${EXE} ${args}\nexit code: ${rc}\nstdout: ${out}\nstderr: ${err}")

if(NOT rc STREQUAL EXPECT_RC)
  message(FATAL_ERROR "expected exit code ${EXPECT_RC}, got '${rc}'")
endif()
if(DEFINED EXPECT_OUTPUT AND NOT "${out}${err}" MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "output does not match '${EXPECT_OUTPUT}'")
endif()
