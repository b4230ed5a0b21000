# irpos_dds_settings: the `dds` config section (keys, flags, checks) that irpos-service,
# irpos-can-bridge and irpos-mavlink share. Plain data and YAML; no participant is made here.
add_library(irpos_dds_settings src/dds_settings.cpp)
target_include_directories(irpos_dds_settings PUBLIC include)
target_link_libraries(irpos_dds_settings PUBLIC irpos_dds_security irpos_yaml
  PRIVATE irpos_common CLI11::CLI11 irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_dds_settings_tests src/dds_settings_test.cpp)
  target_link_libraries(irpos_dds_settings_tests PRIVATE irpos_dds_settings CLI11::CLI11
    GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_dds_settings_tests PROPERTIES LABELS unit)
endif()
