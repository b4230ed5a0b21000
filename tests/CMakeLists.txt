# System tests: whole-pipeline round trips, golden frames and tool-level behaviour.
# (Unit tests live beside the code they test.)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/integration/CMakeLists.txt)
  add_subdirectory(integration)
endif()
