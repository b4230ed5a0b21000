# irpos_yaml: table-driven YAML config reading (unknown keys and bad values named by their
# dotted path), shared by irpos-service's and irpos-can-bridge's configs.
find_package(yaml-cpp REQUIRED)
add_library(irpos_yaml src/table.cpp src/documents.cpp)
add_library(irpos::yaml ALIAS irpos_yaml)
target_include_directories(irpos_yaml PUBLIC include)
target_link_libraries(irpos_yaml PUBLIC yaml-cpp PRIVATE irpos_common irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_yaml_tests src/documents_test.cpp)
  target_link_libraries(irpos_yaml_tests PRIVATE irpos_yaml GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_yaml_tests PROPERTIES LABELS unit TIMEOUT 30)
endif()
