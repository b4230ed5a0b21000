# irpos-service --record-mcap read back by Foxglove's MCAP library (@mcap/core, pinned in
# package.json + package-lock.json): record.test.mjs runs the service on sim: itself (the
# dashboard's service.mjs starts it). `npm ci` is a fixture, in a copy in the build tree so
# node_modules never lands in the sources. node/npm are checked in tests/system/dashboard/.
set(js_dir ${CMAKE_CURRENT_BINARY_DIR}/node)
foreach(f package.json package-lock.json record.test.mjs)
  configure_file(${f} ${js_dir}/${f} COPYONLY)
endforeach()
configure_file(../dashboard/service.mjs ${js_dir}/service.mjs COPYONLY)

add_test(NAME mcap_npm_ci COMMAND ${IRPOS_NPM} ci --no-audit --no-fund
  WORKING_DIRECTORY ${js_dir})
set_tests_properties(mcap_npm_ci PROPERTIES LABELS system FIXTURES_SETUP mcap_npm
  RESOURCE_LOCK mcap_npm TIMEOUT 300)

add_test(NAME mcap_record_read COMMAND ${IRPOS_NODE} --test record.test.mjs
  WORKING_DIRECTORY ${js_dir})
set_tests_properties(mcap_record_read PROPERTIES LABELS system FIXTURES_REQUIRED mcap_npm
  TIMEOUT 120
  ENVIRONMENT "IRPOS_SERVICE=$<TARGET_FILE:irpos-service>;IRPOS_XML_PROFILES=${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml")
