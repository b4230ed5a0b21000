# irpos-calibrate's command line on a folder rendered at test time. A ctest command:
#   cmake -DRENDER=<irpos-calib-render-views> -DCALIBRATE=<irpos-calibrate> -DDIR=<folder>
#         -DKIND=good|parallel|few [-DREPLAY=--replay] -DARGS=<arg|arg|...> -DEXPECT_RC=<code>
#         -DEXPECT_OUTPUT=<regex> -P run_calibrate_cli.cmake
# @DIR@ in ARGS stands for the folder. On success (rc 0) the written YAML must load as the
# service loads it: the header says it is OpenCV FileStorage with the four fields.
cmake_minimum_required(VERSION 3.22)

execute_process(COMMAND "${RENDER}" "${DIR}" "${KIND}" ${REPLAY} RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "rendering the views failed: ${rc}")
endif()
file(REMOVE "${DIR}.yaml")
string(REPLACE "@DIR@" "${DIR}" args "${ARGS}")
string(REPLACE "|" ";" args "${args}")
execute_process(COMMAND "${CALIBRATE}" ${args} TIMEOUT 100
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err INPUT_FILE /dev/null)
message(STATUS "command: ${CALIBRATE} ${args}\nexit code: ${rc}\nstdout: ${out}\nstderr: ${err}")
if(NOT rc STREQUAL EXPECT_RC)
  message(FATAL_ERROR "expected exit code ${EXPECT_RC}, got '${rc}'")
endif()
if(NOT "${out}${err}" MATCHES "${EXPECT_OUTPUT}")
  message(FATAL_ERROR "output does not match '${EXPECT_OUTPUT}'")
endif()
if(rc EQUAL 0)
  file(READ "${DIR}.yaml" yaml)
  foreach(key image_width image_height camera_matrix distortion_coefficients)
    if(NOT yaml MATCHES "${key}:")
      message(FATAL_ERROR "${DIR}.yaml has no ${key}:\n${yaml}")
    endif()
  endforeach()
  # fx within 1 % of the rendering camera's 352 px.
  if(NOT out MATCHES "fx (34[89]|35[0-5])\\.")
    message(FATAL_ERROR "fx is not within 1 % of 352 px")
  endif()
elseif(EXISTS "${DIR}.yaml")
  message(FATAL_ERROR "a rejected calibration must not write ${DIR}.yaml")
endif()
