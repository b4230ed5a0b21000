# Thin binaries over the libraries.
add_subdirectory(sim)
add_subdirectory(eval)
if(IRPOS_BUILD_BENCH)
  add_subdirectory(bench)
endif()
