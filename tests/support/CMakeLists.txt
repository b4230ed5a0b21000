# Test support: what several test executables need, once (header-only).
#  irpos_test_support: TempDir, ChildProcess, the loopback DDS profile (read from
#    service/dds/profiles/loopback.xml, never a copy).
#  irpos_test_dds: plus a plain Fast DDS reader/writer participant (DdsTestParticipant) and
#    sample collector for the DDS, system and dashboard tests.
add_library(irpos_test_support INTERFACE)
target_include_directories(irpos_test_support INTERFACE include)
target_compile_definitions(irpos_test_support INTERFACE
  IRPOS_LOOPBACK_PROFILE="${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml")

add_library(irpos_test_dds INTERFACE)
target_link_libraries(irpos_test_dds INTERFACE irpos_test_support irpos_dds irpos_dds_msgs)
