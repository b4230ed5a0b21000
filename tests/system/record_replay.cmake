# irpos-service --record, then a replay of the recording recorded again: the second recording must
# equal the first bit for bit (frames.csv, every PNG, fixes.csv without the wall-time column), so
# a `dir:` replay of a recording gives the fixes of the recorded run. Also: an unwritable record
# folder is reported with the path and the reason while the service goes on. A ctest command:
#   cmake -DEXE=<irpos-service> -DSOURCE=<replay folder> -DWORK=<scratch folder>
#         -DXML=<loopback profile> -P record_replay.cmake
cmake_minimum_required(VERSION 3.22)

file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(common --domain-id 231 --xml-profiles ${XML})

function(run_service out_var)
  execute_process(COMMAND "${EXE}" ${ARGN} ${common} TIMEOUT 30
    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${EXE} ${ARGN}\nexit code: ${rc}\n${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "irpos-service exited with '${rc}'")
  endif()
  set(${out_var} "${out}${err}" PARENT_SCOPE)
endfunction()

# Rows of fixes.csv without column 34 (total_us: wall time, not part of the result).
function(fix_rows dir out_var)
  file(STRINGS "${dir}/fixes.csv" lines)
  string(REPEAT "[^,]*," 33 first_33)  # CMake regexes have no {n}
  set(rows "")
  foreach(line IN LISTS lines)
    string(REGEX REPLACE "^(${first_33})[^,]*," "\\1," line "${line}")
    list(APPEND rows "${line}")
  endforeach()
  set(${out_var} "${rows}" PARENT_SCOPE)
endfunction()

run_service(first --source dir:${SOURCE} --record ${WORK}/first)
if(NOT first MATCHES "stopped: ([0-9]+) frames in, ([0-9]+) out, 0 dropped")
  message(FATAL_ERROR "no final line without drops")
endif()
set(frames ${CMAKE_MATCH_2})
if(NOT first MATCHES "recorder: ${frames} frame\\(s\\) recorded to '${WORK}/first', 0 dropped")
  message(FATAL_ERROR "the recorder did not record the ${frames} frames")
endif()
run_service(second --source dir:${WORK}/first --record ${WORK}/second)
if(NOT second MATCHES "recorder: ${frames} frame\\(s\\) recorded to '${WORK}/second', 0 dropped")
  message(FATAL_ERROR "the replay was not recorded frame for frame")
endif()

file(GLOB pngs RELATIVE "${WORK}/first" "${WORK}/first/*.png")
list(LENGTH pngs n)
if(NOT n EQUAL frames)
  message(FATAL_ERROR "${n} PNG files for ${frames} frames")
endif()
foreach(f IN LISTS pngs ITEMS frames.csv calibration.yaml)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files "${WORK}/first/${f}"
    "${WORK}/second/${f}" RESULT_VARIABLE differ)
  if(differ)
    message(FATAL_ERROR "${f} of the replay's recording differs from the original's")
  endif()
endforeach()
fix_rows("${WORK}/first" a)
fix_rows("${WORK}/second" b)
if(NOT a STREQUAL b)
  message(FATAL_ERROR "fixes differ:\n${a}\n---\n${b}")
endif()
list(LENGTH a rows)
message(STATUS "${frames} frames: PNGs, frames.csv and ${rows} fixes.csv lines bit-identical")

# A folder below a regular file cannot be created (ENOTDIR, also for root): reported, and the
# service publishes every frame all the same.
file(WRITE "${WORK}/plain_file" "x")
run_service(bad --source dir:${SOURCE} --record ${WORK}/plain_file/rec)
if(NOT bad MATCHES "recording to '${WORK}/plain_file/rec' stopped: cannot create replay folder '[^']*': Not a directory; the service goes on")
  message(FATAL_ERROR "no clear message for the unwritable folder")
endif()
if(NOT bad MATCHES "stopped: ${frames} frames in, ${frames} out")
  message(FATAL_ERROR "the service did not go on publishing")
endif()
