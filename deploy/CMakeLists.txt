# What the vehicle's Linux needs besides the binaries (each binary's install() is beside its
# target): systemd units and example configurations for /etc/irpos. See README.md, "Running on
# the vehicle". The units name /usr/local/bin; with another prefix, edit ExecStart (or use a
# drop-in).
install(FILES systemd/irpos-service.service systemd/irpos-can-bridge.service
  DESTINATION lib/systemd/system)
install(FILES ${PROJECT_SOURCE_DIR}/service/app/irpos.yaml DESTINATION share/irpos/examples)
install(FILES ${PROJECT_SOURCE_DIR}/can_bridge/irpos-can-bridge.yaml
  DESTINATION share/irpos/examples RENAME can_bridge.yaml)
install(FILES ${PROJECT_SOURCE_DIR}/README.md DESTINATION share/doc/irpos)

if(IRPOS_BUILD_TESTS)
  # systemd-analyze verify: unit syntax, known settings. It also wants the ExecStart binaries;
  # the check script points them at the build's own (or skips, exit 77, without systemd).
  add_test(NAME irpos_systemd_units_verify
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/systemd/verify.sh ${CMAKE_CURRENT_SOURCE_DIR}/systemd
      ${CMAKE_CURRENT_BINARY_DIR}/systemd-verify)
  set_tests_properties(irpos_systemd_units_verify PROPERTIES LABELS unit SKIP_RETURN_CODE 77)
endif()
