# Whole-build sanitizer and fuzzing instrumentation (scripts/sanitize.sh, scripts/fuzz.sh;
# DEVELOPERS.md "Sanitizers and fuzzing"). Applied to every target of the build, so a library
# and the test that drives it are instrumented alike.
#   IRPOS_SANITIZE=address,undefined   ASan + UBSan (GCC or Clang)
#   IRPOS_SANITIZE=thread              TSan
#   IRPOS_FUZZ=ON                      libFuzzer targets (tests/fuzz); Clang only, and implies
#                                      ASan + UBSan with libFuzzer's coverage on every target
set(IRPOS_SANITIZE "" CACHE STRING
  "Sanitizers for every target, as -fsanitize= takes them (e.g. address,undefined or thread)")
option(IRPOS_FUZZ "Build the libFuzzer targets of tests/fuzz (Clang)" OFF)

if(IRPOS_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "IRPOS_FUZZ needs Clang (libFuzzer): configure with "
      "-DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang")
  endif()
  if(IRPOS_SANITIZE)
    message(FATAL_ERROR "IRPOS_FUZZ brings its own sanitizers; leave IRPOS_SANITIZE empty")
  endif()
  # fuzzer-no-link: coverage for libFuzzer everywhere; only the fuzz targets link its main().
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
    -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
elseif(IRPOS_SANITIZE)
  # UBSan findings abort (a test fails) instead of printing and going on.
  add_compile_options(-fsanitize=${IRPOS_SANITIZE} -fno-omit-frame-pointer)
  if(IRPOS_SANITIZE MATCHES "undefined")
    add_compile_options(-fno-sanitize-recover=undefined)
  endif()
  add_link_options(-fsanitize=${IRPOS_SANITIZE})
endif()
