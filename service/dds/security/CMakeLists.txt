# DDS Security (issue #12): irpos_dds_security turns a keystore in the SROS 2 layout and an
# enclave name (config keys dds.security.*, or ROS_SECURITY_* as ROS 2 reads them) into Fast DDS
# participant properties, after checking the enclave's files with OpenSSL. templates/ holds the
# governance and permissions documents scripts/irpos-keystore fills and signs.
find_package(OpenSSL REQUIRED)

add_library(irpos_dds_security src/security.cpp src/security_config.cpp)
add_library(irpos::dds_security ALIAS irpos_dds_security)
target_include_directories(irpos_dds_security PUBLIC include)
# irpos_yaml: the dds.security table both binaries' configs read (security_config.hpp).
target_link_libraries(irpos_dds_security PUBLIC fastrtps irpos_yaml
  PRIVATE OpenSSL::Crypto irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_dds_security_unit_tests src/security_test.cpp)
  target_link_libraries(irpos_dds_security_unit_tests PRIVATE irpos_dds_security OpenSSL::Crypto
    GTest::gtest_main irpos_warnings)
  target_compile_definitions(irpos_dds_security_unit_tests PRIVATE
    IRPOS_KEYSTORE_TOOL="${PROJECT_SOURCE_DIR}/scripts/irpos-keystore")
  gtest_discover_tests(irpos_dds_security_unit_tests PROPERTIES LABELS unit TIMEOUT 60)
endif()

install(FILES templates/governance.xml templates/permissions.xml DESTINATION share/irpos/security)
install(PROGRAMS ${PROJECT_SOURCE_DIR}/scripts/irpos-keystore DESTINATION bin)

# irpos-dds-security-bench: writer -> reader latency with security on and off in one run
# (docs/security.md). Not installed: it needs the source tree's irpos-keystore by default.
add_executable(irpos-dds-security-bench bench/latency.cpp)
target_link_libraries(irpos-dds-security-bench PRIVATE irpos_dds_security irpos_dds irpos_dds_msgs
  CLI11::CLI11 irpos_warnings)
target_compile_definitions(irpos-dds-security-bench PRIVATE
  IRPOS_KEYSTORE_TOOL="${PROJECT_SOURCE_DIR}/scripts/irpos-keystore")
