# DDS side of the service: code generated from idl/ by fastddsgen at build time (irpos_dds_msgs)
# and irpos_dds (the participant factory, typed topics, Fix -> message conversion, ROS 2 topic
# names, ServicePublisher).
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(spdlog REQUIRED)
find_program(FASTDDSGEN fastddsgen REQUIRED)

# The IDL files, relative to idl/ without .idl, in the ROS 2 layout <package>/msg/<Type>.
set(irpos_idl_dir ${PROJECT_SOURCE_DIR}/idl)
set(irpos_idl_types
  builtin_interfaces/msg/Time
  std_msgs/msg/Header
  geometry_msgs/msg/Point
  geometry_msgs/msg/Quaternion
  geometry_msgs/msg/Pose
  geometry_msgs/msg/PoseStamped
  geometry_msgs/msg/PoseWithCovariance
  geometry_msgs/msg/PoseWithCovarianceStamped
  geometry_msgs/msg/Vector3
  geometry_msgs/msg/Twist
  geometry_msgs/msg/TwistWithCovariance
  geometry_msgs/msg/Transform
  geometry_msgs/msg/TransformStamped
  nav_msgs/msg/Odometry
  tf2_msgs/msg/TFMessage
  sensor_msgs/msg/Imu
  sensor_msgs/msg/CompressedImage
  irpos_msgs/msg/Fix
  irpos_msgs/msg/Status
  irpos_msgs/msg/CanStatus
  irpos_msgs/msg/BodyState
  irpos_msgs/msg/LedSet
  irpos_msgs/msg/SiteMap
  px4_msgs/msg/VehicleOdometry)
set(irpos_idl_files "")
foreach(type IN LISTS irpos_idl_types)
  list(APPEND irpos_idl_files ${irpos_idl_dir}/${type}.idl)
endforeach()

# fastddsgen writes flat into -d, and also regenerates every included type there. The generated
# headers include dependencies as "<package>/msg/<Type>.h", so each type is generated into its
# own scratch dir and only its own four files are copied into generated/<package>/msg/ (this
# also keeps parallel runs from rewriting each other's files).
set(gen_root ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(gen_sources "")
foreach(type IN LISTS irpos_idl_types)
  get_filename_component(name ${type} NAME)
  get_filename_component(package_dir ${type} DIRECTORY)
  set(scratch ${CMAKE_CURRENT_BINARY_DIR}/fastddsgen/${name})
  set(out ${gen_root}/${package_dir})
  set(files ${name}.h ${name}.cxx ${name}PubSubTypes.h ${name}PubSubTypes.cxx)
  set(outputs "")
  set(scratch_files "")
  foreach(f IN LISTS files)
    list(APPEND outputs ${out}/${f})
    list(APPEND scratch_files ${scratch}/${f})
  endforeach()
  add_custom_command(OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E rm -rf ${scratch}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${scratch}/tmp ${out}
    COMMAND ${FASTDDSGEN} -typeros2 -cs -replace -I ${irpos_idl_dir} -t ${scratch}/tmp -d ${scratch}
      ${irpos_idl_dir}/${type}.idl
    COMMAND ${CMAKE_COMMAND} -E copy ${scratch_files} ${out}/
    # Any IDL may be included by this one: regenerate on any change (a few seconds each).
    DEPENDS ${irpos_idl_files}
    COMMENT "fastddsgen ${type}.idl"
    VERBATIM)
  list(APPEND gen_sources ${out}/${name}.cxx ${out}/${name}PubSubTypes.cxx)
endforeach()

# Generated code, built without irpos_warnings (not ours to fix); its headers are SYSTEM so
# including them from our code under -Werror stays clean.
add_library(irpos_dds_msgs STATIC ${gen_sources})
target_include_directories(irpos_dds_msgs SYSTEM PUBLIC ${gen_root})
target_link_libraries(irpos_dds_msgs PUBLIC fastrtps fastcdr)

add_library(irpos_dds
  src/body_convert.cpp
  src/can_status_reader.cpp
  src/convert.cpp
  src/imu_reader.cpp
  src/foreign_writers.cpp
  src/participant.cpp
  src/topic.cpp
  src/topics.cpp
  src/publisher.cpp)
add_library(irpos::dds ALIAS irpos_dds)
target_include_directories(irpos_dds PUBLIC include)
target_link_libraries(irpos_dds
  PUBLIC irpos_dds_msgs irpos_vision irpos_body irpos_common irpos_dds_settings fastrtps fastcdr
  PRIVATE spdlog::spdlog irpos_warnings)

if(IRPOS_BUILD_TESTS)
  add_executable(irpos_dds_unit_tests
    src/body_convert_test.cpp
    src/can_status_reader_test.cpp
    src/convert_test.cpp
    src/imu_reader_test.cpp
    src/participant_config_test.cpp
    src/topics_test.cpp
    src/wire_test.cpp)
  target_link_libraries(irpos_dds_unit_tests PRIVATE irpos_dds GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_dds_unit_tests PROPERTIES LABELS unit)

  # Pub/sub over UDPv4 on loopback; every test uses its own DDS domain (see the test) so ctest -j
  # and other processes on the machine do not cross-talk. TIMEOUT: a hang fails, it never blocks.
  add_executable(irpos_dds_loopback_tests src/loopback_test.cpp src/body_loopback_test.cpp
    src/publisher_config_test.cpp src/participant_test.cpp)
  target_link_libraries(irpos_dds_loopback_tests PRIVATE irpos_dds irpos_test_dds
    GTest::gtest_main irpos_warnings)
  gtest_discover_tests(irpos_dds_loopback_tests PROPERTIES LABELS integration TIMEOUT 30)
endif()

# Interop: Cyclone DDS C programs read rt/irpos/pose, PX4's topic and (joining late) the latched
# rt/irpos/site from ServicePublisher
# (cyclonedds-dev and
# cyclonedds-tools' idlc; skipped with a message when they are missing).
find_package(CycloneDDS QUIET)
find_program(CYCLONE_IDLC idlc)
if(IRPOS_BUILD_TESTS AND CycloneDDS_FOUND AND CYCLONE_IDLC)
  enable_language(C)
  set(cyclone_gen ${CMAKE_CURRENT_BINARY_DIR}/cyclone)
  set(cyclone_types builtin_interfaces/msg/Time std_msgs/msg/Header geometry_msgs/msg/Point
    geometry_msgs/msg/Quaternion geometry_msgs/msg/Pose geometry_msgs/msg/PoseStamped)
  # irpos/site's types, for the late-joining (transient-local) reader.
  set(cyclone_site_types irpos_msgs/msg/LedSet irpos_msgs/msg/SiteMap)
  set(cyclone_sources "")
  set(cyclone_site_sources "")
  foreach(type IN LISTS cyclone_types cyclone_site_types)
    # -t: no XTypes type information (Fast DDS 2.9 sends none; names alone must match).
    add_custom_command(OUTPUT ${cyclone_gen}/${type}.c ${cyclone_gen}/${type}.h
      COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_gen}
      COMMAND ${CYCLONE_IDLC} -t -I ${irpos_idl_dir} -b ${irpos_idl_dir} -o ${cyclone_gen}
        ${irpos_idl_dir}/${type}.idl
      DEPENDS ${irpos_idl_files}
      COMMENT "idlc ${type}.idl"
      VERBATIM)
    if(type IN_LIST cyclone_site_types)
      list(APPEND cyclone_site_sources ${cyclone_gen}/${type}.c)
    else()
      list(APPEND cyclone_sources ${cyclone_gen}/${type}.c)
    endif()
  endforeach()
  # The readers' shared part (arguments, participant, reader, wait for the first sample).
  add_library(irpos_cyclone_first_sample STATIC interop/cyclone_first_sample.c)
  target_include_directories(irpos_cyclone_first_sample PUBLIC interop)
  target_link_libraries(irpos_cyclone_first_sample PUBLIC CycloneDDS::ddsc)
  add_executable(irpos_cyclone_pose_reader interop/cyclone_pose_reader.c ${cyclone_sources})
  target_include_directories(irpos_cyclone_pose_reader PRIVATE ${cyclone_gen})
  target_link_libraries(irpos_cyclone_pose_reader PRIVATE irpos_cyclone_first_sample)
  add_executable(irpos_cyclone_site_reader interop/cyclone_site_reader.c ${cyclone_sources}
    ${cyclone_site_sources})
  target_include_directories(irpos_cyclone_site_reader PRIVATE ${cyclone_gen})
  target_link_libraries(irpos_cyclone_site_reader PRIVATE irpos_cyclone_first_sample)

  # PX4's topic, read from the reader's own copy of the IDL (interop/px4_msgs), not idl/'s.
  set(cyclone_px4_idl ${CMAKE_CURRENT_SOURCE_DIR}/interop)
  add_custom_command(OUTPUT ${cyclone_gen}/px4_msgs/msg/VehicleOdometry.c
      ${cyclone_gen}/px4_msgs/msg/VehicleOdometry.h
    COMMAND ${CMAKE_COMMAND} -E make_directory ${cyclone_gen}
    COMMAND ${CYCLONE_IDLC} -t -I ${cyclone_px4_idl} -b ${cyclone_px4_idl} -o ${cyclone_gen}
      ${cyclone_px4_idl}/px4_msgs/msg/VehicleOdometry.idl
    DEPENDS ${cyclone_px4_idl}/px4_msgs/msg/VehicleOdometry.idl
    COMMENT "idlc interop/px4_msgs/msg/VehicleOdometry.idl"
    VERBATIM)
  add_executable(irpos_cyclone_px4_reader interop/cyclone_px4_reader.c
    ${cyclone_gen}/px4_msgs/msg/VehicleOdometry.c)
  target_include_directories(irpos_cyclone_px4_reader PRIVATE ${cyclone_gen})
  target_link_libraries(irpos_cyclone_px4_reader PRIVATE irpos_cyclone_first_sample m)

  add_executable(irpos_dds_interop_tests src/interop_test.cpp)
  target_link_libraries(irpos_dds_interop_tests PRIVATE irpos_dds irpos_test_support
    GTest::gtest_main irpos_warnings)
  target_compile_definitions(irpos_dds_interop_tests PRIVATE
    IRPOS_CYCLONE_READER="$<TARGET_FILE:irpos_cyclone_pose_reader>"
    IRPOS_CYCLONE_PX4_READER="$<TARGET_FILE:irpos_cyclone_px4_reader>"
    IRPOS_CYCLONE_SITE_READER="$<TARGET_FILE:irpos_cyclone_site_reader>")
  add_dependencies(irpos_dds_interop_tests irpos_cyclone_pose_reader irpos_cyclone_px4_reader
    irpos_cyclone_site_reader)
  gtest_discover_tests(irpos_dds_interop_tests PROPERTIES LABELS integration TIMEOUT 30)
elseif(IRPOS_BUILD_TESTS)
  message(STATUS "Cyclone DDS or idlc not found: no Fast DDS -> Cyclone interop test")
endif()

# The loopback-only participant profile, for users of an installed irpos (the Docker image:
# irpos-service --xml-profiles <prefix>/share/irpos/dds/loopback.xml).
install(FILES profiles/loopback.xml DESTINATION share/irpos/dds)
