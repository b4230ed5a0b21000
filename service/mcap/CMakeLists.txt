# irpos_mcap: an MCAP file writer from the specification (records, chunks, indexes, summary,
# CRC32); no DDS, no threads, no compression library. irpos-service's --record-mcap uses it.
add_library(irpos_mcap src/writer.cpp src/reader.cpp)
add_library(irpos::mcap ALIAS irpos_mcap)
target_include_directories(irpos_mcap PUBLIC include)
target_link_libraries(irpos_mcap PRIVATE irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_mcap_tests src/writer_test.cpp)
  target_link_libraries(irpos_mcap_tests PRIVATE irpos_mcap GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_mcap_tests PROPERTIES LABELS unit)
endif()
