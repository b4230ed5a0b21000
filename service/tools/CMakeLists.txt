# Thin binaries over the libraries.
add_subdirectory(sim)
add_subdirectory(eval)
add_subdirectory(service)
if(IRPOS_BUILD_BENCH)
  add_subdirectory(bench)
  add_subdirectory(latency)
endif()
