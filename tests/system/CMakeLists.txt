# System tests: irpos-service as a separate process, seen through DDS from the test process
# (fix/pose content, QoS, discovery server) and its command line on bad input. ctest label:
# system. They spawn processes and run for seconds, so each has a TIMEOUT and runs alone
# (RUN_SERIAL): frame drops under a loaded CI machine would show up as lost sequence numbers.
add_executable(irpos_system_tests
  cross_process_test.cpp
  qos_test.cpp
  discovery_server_test.cpp
  echo_bad_utf8_test.cpp)
target_link_libraries(irpos_system_tests PRIVATE
  irpos_test_dds irpos_sim irpos_vision fastrtps fastcdr GTest::gtest_main irpos_warnings)
target_compile_definitions(irpos_system_tests PRIVATE
  IRPOS_SERVICE_EXE="$<TARGET_FILE:irpos-service>"
  IRPOS_ECHO_EXE="$<TARGET_FILE:irpos-dds-echo>")
add_dependencies(irpos_system_tests irpos-service irpos-dds-echo)
gtest_discover_tests(irpos_system_tests PROPERTIES LABELS system TIMEOUT 60 RUN_SERIAL TRUE)

# The vehicle body's topics (issue #14) from irpos-service with a non-trivial mounting: irpos/body
# against irpos/fix, PX4's vehicle_visual_odometry against irpos/body.
add_executable(irpos_body_system_tests body_test.cpp)
target_link_libraries(irpos_body_system_tests PRIVATE irpos_test_dds irpos_dds_msgs fastrtps
  fastcdr Eigen3::Eigen GTest::gtest_main irpos_warnings)
target_compile_definitions(irpos_body_system_tests PRIVATE
  IRPOS_SERVICE_EXE="$<TARGET_FILE:irpos-service>")
add_dependencies(irpos_body_system_tests irpos-service)
gtest_discover_tests(irpos_body_system_tests PROPERTIES LABELS system TIMEOUT 60 RUN_SERIAL TRUE)

# DDS Security with Fast DDS on a keystore of scripts/irpos-keystore (dds_security_test.cpp):
# who may read and write the fix, and a capture of the UDP payloads. Each test process runs in a
# network namespace of its own (loopback only, nothing of other processes on its wire).
add_executable(irpos_dds_security_system_tests dds_security_test.cpp)
target_link_libraries(irpos_dds_security_system_tests PRIVATE irpos_test_dds irpos_dds_security
  irpos_dds_msgs fastrtps fastcdr GTest::gtest irpos_warnings)
target_compile_definitions(irpos_dds_security_system_tests PRIVATE
  IRPOS_KEYSTORE_TOOL="${PROJECT_SOURCE_DIR}/scripts/irpos-keystore")
if(TARGET irpos_cyclone_pose_reader)  # Cyclone DDS with its security plugins reads the pose
  target_compile_definitions(irpos_dds_security_system_tests PRIVATE
    IRPOS_CYCLONE_READER="$<TARGET_FILE:irpos_cyclone_pose_reader>")
  add_dependencies(irpos_dds_security_system_tests irpos_cyclone_pose_reader)
endif()
# 120 s: the Cyclone reader may need three 15 s attempts (dds_security_test.cpp).
gtest_discover_tests(irpos_dds_security_system_tests PROPERTIES LABELS system TIMEOUT 120)

# The vehicle's attitude from an IMU in another process: this test's own Fast DDS participant
# publishes sensor_msgs/Imu as MAVROS would, irpos-service (attitude.enable) uses it.
add_executable(irpos_attitude_system_tests attitude_test.cpp)
target_link_libraries(irpos_attitude_system_tests PRIVATE irpos_test_dds fastrtps fastcdr
  GTest::gtest_main irpos_warnings)
target_compile_definitions(irpos_attitude_system_tests PRIVATE
  IRPOS_SERVICE_EXE="$<TARGET_FILE:irpos-service>")
add_dependencies(irpos_attitude_system_tests irpos-service)
gtest_discover_tests(irpos_attitude_system_tests PROPERTIES LABELS system TIMEOUT 60
  RUN_SERIAL TRUE)
# One trusted fix writer (issue #12) with the real binaries: irpos-service, irpos-can-bridge
# writing its frames to a candump log (--can-log; no SocketCAN here), and an intruder writing
# the fix with x = 10 m; without DDS Security and with it (ROS_SECURITY_*), and bad enclave
# files (exit 2). Its own network namespace, so it needs no RUN_SERIAL.
find_package(OpenSSL REQUIRED)
add_executable(irpos_fix_writer_trust_tests fix_writer_trust_test.cpp)
target_link_libraries(irpos_fix_writer_trust_tests PRIVATE irpos_test_dds OpenSSL::Crypto
  fastrtps fastcdr GTest::gtest irpos_warnings)
target_compile_definitions(irpos_fix_writer_trust_tests PRIVATE
  IRPOS_SERVICE_EXE="$<TARGET_FILE:irpos-service>"
  IRPOS_BRIDGE_EXE="$<TARGET_FILE:irpos-can-bridge>"
  IRPOS_KEYSTORE_TOOL="${PROJECT_SOURCE_DIR}/scripts/irpos-keystore")
add_dependencies(irpos_fix_writer_trust_tests irpos-service irpos-can-bridge)
gtest_discover_tests(irpos_fix_writer_trust_tests PROPERTIES LABELS system TIMEOUT 120)

# irpos-service's dashboard over HTTP/WebSocket (--dashboard-port 0, port read from the log);
# the Beast client of the dashboard's own tests (dashboard/src/test_client.hpp).
find_package(Boost 1.74 REQUIRED)
find_package(Threads REQUIRED)
# dashboard_can_status_test writes irpos/can_status as the CAN bridge does.
# dashboard_tls_test: HTTPS with a certificate of scripts/irpos-keystore (OpenSSL client).
find_package(OpenSSL REQUIRED)
add_executable(irpos_dashboard_system_tests dashboard_service_test.cpp
  dashboard_can_status_test.cpp dashboard_tls_test.cpp)
target_include_directories(irpos_dashboard_system_tests PRIVATE ${PROJECT_SOURCE_DIR}/dashboard/src)
target_link_libraries(irpos_dashboard_system_tests PRIVATE Boost::headers Threads::Threads
  nlohmann_json::nlohmann_json opencv_imgcodecs irpos_test_dds fastrtps fastcdr
  OpenSSL::SSL OpenSSL::Crypto GTest::gtest_main irpos_warnings)
target_compile_definitions(irpos_dashboard_system_tests PRIVATE
  IRPOS_SERVICE_EXE="$<TARGET_FILE:irpos-service>"
  IRPOS_KEYSTORE_TOOL="${PROJECT_SOURCE_DIR}/scripts/irpos-keystore")
add_dependencies(irpos_dashboard_system_tests irpos-service)
gtest_discover_tests(irpos_dashboard_system_tests PROPERTIES LABELS system TIMEOUT 60 RUN_SERIAL TRUE)

# One test per "name|flag|value|exit code|output regex" case: `exe flag value` must exit with
# that code and print a match (run_service_cli.cmake: stdout + stderr).
function(add_cli_cases prefix exe)
  foreach(case IN LISTS ARGN)
    string(REPLACE "|" ";" parts "${case}")
    list(GET parts 0 name)
    list(GET parts 1 flag)
    list(GET parts 2 value)
    list(GET parts 3 rc)
    list(GET parts 4 regex)
    add_test(NAME ${prefix}_${name}
      COMMAND ${CMAKE_COMMAND} -DEXE=${exe} "-DARGS=${flag}|${value}" -DEXPECT_RC=${rc}
        "-DEXPECT_OUTPUT=${regex}" -P ${CMAKE_CURRENT_SOURCE_DIR}/run_service_cli.cmake)
    set_tests_properties(${prefix}_${name} PROPERTIES LABELS system TIMEOUT 30)
  endforeach()
endfunction()

# irpos-service's command line on bad input: exit code 2 and a message naming the problem.
# run_service_cli.cmake is run_cli.cmake matching stdout + stderr: spdlog logs to stdout.
set(run_cli ${CMAKE_CURRENT_SOURCE_DIR}/run_service_cli.cmake)
set(service_exe $<TARGET_FILE:irpos-service>)
set(unknown_key_yaml ${CMAKE_CURRENT_BINARY_DIR}/unknown_key.yaml)
file(WRITE ${unknown_key_yaml} "source: sim:roll\ndds:\n  domian_id: 3\n")
set(bad_attitude_yaml ${CMAKE_CURRENT_BINARY_DIR}/bad_attitude.yaml)
file(WRITE ${bad_attitude_yaml} "attitude:\n  enable: true\n  topic: mavros/imu/data\n")
# Hostile files (issue #17): a folder or /dev/zero as the config, two YAML documents, a profiles
# file Fast DDS cannot parse (exit 2: systemd must not restart), a calibration nested 50 000 deep
# (OpenCV recursed until SIGSEGV), one of 2^40 px width.
set(hostile_dir ${CMAKE_CURRENT_BINARY_DIR}/hostile)
file(MAKE_DIRECTORY ${hostile_dir}/a_folder)
set(two_docs_yaml ${hostile_dir}/two_docs.yaml)
file(WRITE ${two_docs_yaml} "source: sim:roll\n---\nsource: sim:roll\n")
set(malformed_xml ${hostile_dir}/malformed.xml)
file(WRITE ${malformed_xml} "<?xml version=\"1.0\"?>\n<dds><profiles><participant>\n")
set(deep_calibration ${hostile_dir}/deep_calibration.yaml)
string(REPEAT "[" 50000 deep_open)
file(WRITE ${deep_calibration} "%YAML:1.0\nimage_width: ${deep_open}\n")
set(wide_calibration ${hostile_dir}/wide_calibration.yaml)
file(WRITE ${wide_calibration} "image_width: 1099511627776\nimage_height: 480\n")
# The learned photometry's file (photometry.state_file): damaged, or in a folder that is not one.
set(damaged_photometry ${hostile_dir}/photometry.json)
file(WRITE ${damaged_photometry} "{\"format\": \"irpos photometry state\", \"version\": 1}\n")
set(damaged_photometry_yaml ${hostile_dir}/damaged_photometry.yaml)
file(WRITE ${damaged_photometry_yaml} "photometry:\n  state_file: ${damaged_photometry}\n")
set(nowhere_photometry_yaml ${hostile_dir}/nowhere_photometry.yaml)
file(WRITE ${nowhere_photometry_yaml} "photometry:\n  state_file: /nonexistent/p.json\n")
set(cli_cases
  "photometry_damaged|--config|${damaged_photometry_yaml}|2|photometry state ${damaged_photometry}: sightings missing"
  "photometry_no_folder|--config|${nowhere_photometry_yaml}|2|photometry.state_file: '/nonexistent/p.json' is in '/nonexistent', which is not a folder"
  "config_folder|--config|${hostile_dir}/a_folder|2|cannot read the config file: is a folder, not a file"
  "config_dev_zero|--config|/dev/zero|2|/dev/zero: cannot read the config file: is a character device"
  "config_two_documents|--config|${two_docs_yaml}|2|has 2 YAML documents"
  "xml_profiles_malformed|--xml-profiles|${malformed_xml}|2|dds.xml_profiles: '${malformed_xml}' is not a Fast DDS XML profiles file"
  "xml_profiles_dev_zero|--xml-profiles|/dev/zero|2|dds.xml_profiles: '/dev/zero' is a character device"
  "calibration_deep|--calibration|${deep_calibration}|2|nests too deep for OpenCV's parser"
  "calibration_wide|--calibration|${wide_calibration}|2|the integer '1099511627776' does not fit 32 bits"
  "calibration_dev_zero|--calibration|/dev/zero|2|calibration '/dev/zero': is a character device"
  "unknown_scheme|--source|foo:bar|2|unknown scheme 'foo'"
  "missing_v4l2_device|--source|v4l2:/dev/video99|2|no such device '/dev/video99'"
  "missing_dir|--source|dir:/nonexistent|2|/nonexistent"
  "domain_out_of_range|--domain-id|999|2|dds.domain_id: 999"
  "unknown_yaml_key|--config|${unknown_key_yaml}|2|dds.domian_id: unknown key"
  "attitude_topic_relative|--config|${bad_attitude_yaml}|2|attitude.topic: 'mavros/imu/data' is not a ROS name"
  "namespace_double_slash|--namespace|loc//ir|2|dds.namespace: 'loc//ir' is not a ROS name"
  "record_mcap_no_folder|--record-mcap|/nonexistent/f.mcap|2|record.mcap: '/nonexistent/f.mcap' is in '/nonexistent', which is not a folder"
  "record_mcap_folder|--record-mcap|${hostile_dir}/a_folder|2|record.mcap: '${hostile_dir}/a_folder' is a folder, not a file")
add_cli_cases(irpos_service_cli ${service_exe} ${cli_cases})

# A replay folder with one unreadable PNG: the frame is skipped with a warning, the replay ends
# by itself (dir: sources are finite) and the service exits 0. DDS on lo only, its own domain.
set(bad_golden ${CMAKE_CURRENT_BINARY_DIR}/golden_one_garbage_png)
file(REMOVE_RECURSE ${bad_golden})
file(COPY ${PROJECT_SOURCE_DIR}/tests/data/golden/ DESTINATION ${bad_golden})
file(WRITE ${bad_golden}/frame_000003.png "this is not a PNG\n")
set(lo_xml ${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml)
add_test(NAME irpos_service_cli_dir_with_garbage_png
  COMMAND ${CMAKE_COMMAND} -DEXE=${service_exe}
    "-DARGS=--source|dir:${bad_golden}|--domain-id|232|--xml-profiles|${lo_xml}|--no-dashboard"
    -DEXPECT_RC=0 "-DEXPECT_OUTPUT=skipping.*frame_000003.*stopped: 5 frames in, 5 out"
    -P ${run_cli})
set_tests_properties(irpos_service_cli_dir_with_garbage_png PROPERTIES LABELS system TIMEOUT 30)
# A multi-token namespace (ROS 2 allows '/'-separated tokens; the bridge and the topic names
# always did): accepted, and the topics are under it.
add_test(NAME irpos_service_cli_namespace_with_slash
  COMMAND ${CMAKE_COMMAND} -DEXE=${service_exe}
    "-DARGS=--source|dir:${PROJECT_SOURCE_DIR}/tests/data/golden|--namespace|loc/ir|--domain-id|231|--xml-profiles|${lo_xml}|--no-dashboard"
    -DEXPECT_RC=0 "-DEXPECT_OUTPUT=topics rt/loc/ir/fix rt/loc/ir/pose" -P ${run_cli})
set_tests_properties(irpos_service_cli_namespace_with_slash PROPERTIES LABELS system TIMEOUT 30)

# Signals: SIGHUP, SIGQUIT, SIGUSR1/2 stop cleanly; a closed log pipe kills neither binary.
add_test(NAME irpos_stop_signals
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/stop_signals.sh ${service_exe}
    $<TARGET_FILE:irpos-dds-echo> $<TARGET_FILE:irpos-can-bridge> ${lo_xml})
set_tests_properties(irpos_stop_signals PROPERTIES LABELS system TIMEOUT 120 RUN_SERIAL TRUE)

# --record: a replay of a recording, recorded again, is bit-identical to it; an unwritable
# folder is reported (path, reason) and the service goes on. Domain 231, loopback only.
add_test(NAME irpos_service_record_replay_bit_identical
  COMMAND ${CMAKE_COMMAND} -DEXE=${service_exe} -DSOURCE=${PROJECT_SOURCE_DIR}/tests/data/golden
    -DWORK=${CMAKE_CURRENT_BINARY_DIR}/record_replay -DXML=${lo_xml}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/record_replay.cmake)
set_tests_properties(irpos_service_record_replay_bit_identical PROPERTIES LABELS system TIMEOUT 120)

# The dashboard page in Chromium against irpos-service (node + playwright-core).
add_subdirectory(dashboard)
# --record-mcap read back by @mcap/core (node): indexed, after a SIGKILL, on a full disk.
add_subdirectory(mcap)

# SocketCAN for real, in user-mode-linux (this host's kernel has no AF_CAN; UML boots Debian's
# 6.1 kernel as a process): irpos-service -> DDS -> irpos-can-bridge -> vcan0 -> candump inside
# UML (can_uml_driver, can_uml/init.sh, can_uml/run.sh), then on the host the candump logs are
# decoded with irpos.dbc by candied and compared with the fixes recorded from DDS
# (can_uml/check.test.mjs). A missing linux.uml fails: install-deps.sh brings it.
add_executable(irpos_can_uml_driver can_uml_driver.cpp)
target_link_libraries(irpos_can_uml_driver PRIVATE irpos_test_dds fastrtps fastcdr CLI11::CLI11
  nlohmann_json::nlohmann_json irpos_warnings)
set(can_uml_dir ${CMAKE_CURRENT_BINARY_DIR}/can_uml)
add_test(NAME can_uml_bridge_run
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/can_uml/run.sh ${can_uml_dir}
    $<TARGET_FILE:irpos_can_uml_driver> --service $<TARGET_FILE:irpos-service>
    --bridge $<TARGET_FILE:irpos-can-bridge> --xml-profiles ${lo_xml} --out ${can_uml_dir})
set_tests_properties(can_uml_bridge_run PROPERTIES LABELS system TIMEOUT 360 RUN_SERIAL TRUE
  FIXTURES_SETUP can_uml_logs)
# The check runs where candied is installed (can_dbc_npm_ci in can_bridge/).
set(can_dbc_dir ${PROJECT_BINARY_DIR}/can_bridge/test-dbc)
configure_file(can_uml/check.test.mjs ${can_dbc_dir}/can_uml_check.test.mjs COPYONLY)
add_test(NAME can_uml_bridge_candied COMMAND ${IRPOS_NODE} --test can_uml_check.test.mjs
  WORKING_DIRECTORY ${can_dbc_dir})
set_tests_properties(can_uml_bridge_candied PROPERTIES LABELS system TIMEOUT 60
  FIXTURES_REQUIRED "can_uml_logs;can_dbc_npm"
  ENVIRONMENT "IRPOS_DBC=${PROJECT_SOURCE_DIR}/can_bridge/irpos.dbc;IRPOS_UML_DIR=${can_uml_dir}")

# irpos-can-bridge's command line on bad input: exit code 2 and a message naming the key (these
# run on any kernel: the config is checked before any socket is opened).
set(bridge_exe $<TARGET_FILE:irpos-can-bridge>)
set(bad_bridge_yaml ${CMAKE_CURRENT_BINARY_DIR}/bad_bridge.yaml)
file(WRITE ${bad_bridge_yaml} "can:\n  interfase: vcan0\n")
set(bridge_cli_cases
  "heartbeat_zero|--heartbeat-hz|0|2|bridge.heartbeat_hz: 0 is out of range 1..100"
  "base_id_too_big|--base-id|0x7FE|2|can.base_id: 0x7fe is out of range 0x0..0x7fb"
  "base_id_not_a_number|--base-id|0x3G0|2|--base-id"
  "stale_too_short|--stale-timeout-ms|20|2|bridge.stale_timeout_ms: 20 is out of range"
  "bad_interface|--interface|can/0|2|can.interface: 'can/0'"
  "domain_out_of_range|--domain-id|999|2|dds.domain_id: 999"
  "unknown_yaml_key|--config|${bad_bridge_yaml}|2|can.interfase: unknown key"
  "namespace_double_slash|--namespace|loc//ir|2|dds.namespace: 'loc//ir' is not a ROS name"
  "config_folder|--config|${hostile_dir}/a_folder|2|cannot read the config file: is a folder, not a file"
  "config_dev_zero|--config|/dev/zero|2|/dev/zero: cannot read the config file: is a character device"
  "config_two_documents|--config|${two_docs_yaml}|2|has 2 YAML documents"
  "xml_profiles_malformed|--xml-profiles|${malformed_xml}|2|dds.xml_profiles: '${malformed_xml}' is not a Fast DDS XML profiles file"
  "xml_profiles_dev_zero|--xml-profiles|/dev/zero|2|dds.xml_profiles: '/dev/zero' is a character device")
add_cli_cases(irpos_can_bridge_cli ${bridge_exe} ${bridge_cli_cases})
add_test(NAME irpos_can_bridge_cli_no_af_can
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/can_no_af_can.sh ${bridge_exe})
set_tests_properties(irpos_can_bridge_cli_no_af_can PROPERTIES LABELS system TIMEOUT 30
  SKIP_RETURN_CODE 77)

# irpos-mavlink fed by this test's BodyState writer on loopback, a UDP socket as the flight
# controller (mavlink_test.cpp); node-mavlink then decodes the bytes it received
# (mavlink/test-mavlink/udp.test.mjs).
add_executable(irpos_mavlink_system_tests mavlink_test.cpp)
target_link_libraries(irpos_mavlink_system_tests PRIVATE irpos_test_dds irpos_mavlink
  nlohmann_json::nlohmann_json fastrtps fastcdr GTest::gtest_main irpos_warnings)
target_compile_definitions(irpos_mavlink_system_tests PRIVATE
  IRPOS_MAVLINK_EXE="$<TARGET_FILE:irpos-mavlink>"
  IRPOS_MAVLINK_CAPTURE_DIR="${IRPOS_MAVLINK_JS_DIR}")
add_dependencies(irpos_mavlink_system_tests irpos-mavlink)
add_test(NAME mavlink_udp_system COMMAND irpos_mavlink_system_tests)
set_tests_properties(mavlink_udp_system PROPERTIES LABELS system TIMEOUT 60
  FIXTURES_SETUP mavlink_udp_capture)
add_test(NAME mavlink_udp_node_decoder COMMAND ${IRPOS_NODE} --test udp.test.mjs
  WORKING_DIRECTORY ${IRPOS_MAVLINK_JS_DIR})
set_tests_properties(mavlink_udp_node_decoder PROPERTIES LABELS system
  FIXTURES_REQUIRED "mavlink_npm;mavlink_udp_capture"
  ENVIRONMENT "IRPOS_CAPTURE_DIR=${IRPOS_MAVLINK_JS_DIR}")
# DroneCAN on a real kernel's vcan0 in user-mode-linux (as the CAN bridge's test above):
# irpos-service -> DDS -> irpos-mavlink --transport dronecan -> vcan0 -> candump inside UML, with
# cansend playing the GUI tool (GetNodeInfo) and the flight controller (TIMESYNC in the tunnel);
# then on the host the capture is decoded by a DroneCAN decoder written from the spec and the
# MAVLink inside by node-mavlink (mavlink/test-mavlink/dronecan_uml.test.mjs).
add_executable(irpos_dronecan_uml_driver dronecan_uml_driver.cpp)
target_link_libraries(irpos_dronecan_uml_driver PRIVATE irpos_test_dds irpos_mavlink fastrtps
  fastcdr CLI11::CLI11 nlohmann_json::nlohmann_json irpos_warnings)
set(dronecan_uml_dir ${CMAKE_CURRENT_BINARY_DIR}/dronecan_uml)
add_test(NAME dronecan_uml_run
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/can_uml/run.sh ${dronecan_uml_dir}
    $<TARGET_FILE:irpos_dronecan_uml_driver> --service $<TARGET_FILE:irpos-service>
    --mavlink $<TARGET_FILE:irpos-mavlink> --xml-profiles ${lo_xml} --out ${dronecan_uml_dir})
set_tests_properties(dronecan_uml_run PROPERTIES LABELS system TIMEOUT 360 RUN_SERIAL TRUE
  FIXTURES_SETUP dronecan_uml_logs)
add_test(NAME dronecan_uml_decoder COMMAND ${IRPOS_NODE} --test dronecan_uml.test.mjs
  WORKING_DIRECTORY ${IRPOS_MAVLINK_JS_DIR})
set_tests_properties(dronecan_uml_decoder PROPERTIES LABELS system TIMEOUT 60
  FIXTURES_REQUIRED "mavlink_npm;dronecan_uml_logs"
  ENVIRONMENT "IRPOS_UML_DIR=${dronecan_uml_dir}")
# irpos-mavlink's command line on bad input: exit code 2, the key and value named.
set(mavlink_bad_yaml ${CMAKE_CURRENT_BINARY_DIR}/mavlink_bad_key.yaml)
file(WRITE ${mavlink_bad_yaml} "mavlink:\n  max_rate: 30\n")
set(mavlink_bad_baud_yaml ${CMAKE_CURRENT_BINARY_DIR}/mavlink_bad_baud.yaml)
file(WRITE ${mavlink_bad_baud_yaml} "transport:\n  type: serial\n  serial:\n    baud: 12345\n")
add_cli_cases(irpos_mavlink_cli $<TARGET_FILE:irpos-mavlink>
  "unknown_key|-c|${mavlink_bad_yaml}|2|mavlink\\.max_rate: unknown key"
  "missing_file|-c|/nonexistent/irpos-mavlink.yaml|2|cannot read the config file"
  "bad_transport|--transport|can|2|transport\\.type: 'can' is not udp, serial or dronecan"
  "bad_remote|--udp-remote|localhost:14540|2|transport\\.udp\\.remote: 'localhost:14540'"
  "bad_message|--message|odom|2|mavlink\\.message: 'odom'"
  "bad_baud|-c|${mavlink_bad_baud_yaml}|2|transport\\.serial\\.baud: 12345"
  "bad_rate|--max-rate|0.5|2|mavlink\\.max_rate_hz: 0\\.5"
  "bad_domain|--domain-id|999|2|dds\\.domain_id: 999")
