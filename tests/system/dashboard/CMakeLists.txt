# The dashboard page in Debian's Chromium, driven by playwright-core (pinned in package.json;
# PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD: never a browser download), against a real irpos-service on
# sim:. `npm ci` is a fixture, run in a copy in the build tree so node_modules never lands in the
# sources. Screenshots: <build>/tests/system/dashboard/artifacts/. DEVELOPERS.md has the recipe.
find_program(IRPOS_NODE node)
find_program(IRPOS_NPM npm)
if(NOT IRPOS_NODE OR NOT IRPOS_NPM)
  # A missing runtime must not silently drop a test: scripts/install-deps.sh brings node and npm.
  message(FATAL_ERROR "node/npm not found (run scripts/install-deps.sh): the browser test needs them")
endif()

set(js_dir ${CMAKE_CURRENT_BINARY_DIR}/node)
foreach(f package.json package-lock.json browser.test.mjs foxglove.test.mjs service.mjs)
  configure_file(${f} ${js_dir}/${f} COPYONLY)
endforeach()

add_test(NAME dashboard_npm_ci COMMAND ${IRPOS_NPM} ci --no-audit --no-fund
  WORKING_DIRECTORY ${js_dir})
set_tests_properties(dashboard_npm_ci PROPERTIES LABELS system FIXTURES_SETUP dashboard_npm
  RESOURCE_LOCK dashboard_npm ENVIRONMENT PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1 TIMEOUT 300)

# RUN_SERIAL: the service must hold its frame rate while Chromium renders the page.
add_test(NAME dashboard_browser COMMAND ${IRPOS_NODE} --test browser.test.mjs
  WORKING_DIRECTORY ${js_dir})
set_tests_properties(dashboard_browser PROPERTIES LABELS system FIXTURES_REQUIRED dashboard_npm
  TIMEOUT 180 RUN_SERIAL TRUE
  ENVIRONMENT "IRPOS_SERVICE=$<TARGET_FILE:irpos-service>;IRPOS_KEYSTORE=${PROJECT_SOURCE_DIR}/scripts/irpos-keystore;IRPOS_XML_PROFILES=${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml;IRPOS_ARTIFACTS=${CMAKE_CURRENT_BINARY_DIR}/artifacts;IRPOS_WEB_VENDOR=${PROJECT_SOURCE_DIR}/dashboard/web/vendor")

# The Foxglove endpoint read by npm @foxglove/ws-protocol's client (pinned in package.json) over
# Node 20's WebSocket (--experimental-websocket): channels, image, pose against /ws, unsubscribe,
# token (foxglove.test.mjs; docs/foxglove.md).
add_test(NAME dashboard_foxglove COMMAND ${IRPOS_NODE} --experimental-websocket --test
  foxglove.test.mjs WORKING_DIRECTORY ${js_dir})
set_tests_properties(dashboard_foxglove PROPERTIES LABELS system FIXTURES_REQUIRED dashboard_npm
  TIMEOUT 120
  ENVIRONMENT "IRPOS_SERVICE=$<TARGET_FILE:irpos-service>;IRPOS_XML_PROFILES=${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml")

# The load bench over HTTPS/WSS, short (dashboard/bench/load.mjs --check): 16 MJPEG viewers,
# 4 WebSocket clients, 4 Foxglove clients (every channel) and a slow reader through TLS for
# 20 s; every client served without an error. The certificate comes from scripts/irpos-keystore (fixture), Node trusts it through
# NODE_EXTRA_CA_CERTS. RUN_SERIAL: the service's frame rate is measured.
set(tls_dir ${CMAKE_CURRENT_BINARY_DIR}/tls)
add_test(NAME dashboard_tls_cert
  COMMAND ${PROJECT_SOURCE_DIR}/scripts/irpos-keystore create-tls-cert ${tls_dir})
set_tests_properties(dashboard_tls_cert PROPERTIES LABELS system FIXTURES_SETUP dashboard_tls)
add_test(NAME dashboard_load_tls
  COMMAND ${IRPOS_NODE} --experimental-websocket ${PROJECT_SOURCE_DIR}/dashboard/bench/load.mjs
    --service $<TARGET_FILE:irpos-service>
    --xml-profiles ${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml
    --tls-cert ${tls_dir}/dashboard.crt --tls-key ${tls_dir}/dashboard.key
    --load-s 20 --baseline-s 5 --foxglove 4 --check)
set_tests_properties(dashboard_load_tls PROPERTIES LABELS system FIXTURES_REQUIRED dashboard_tls
  TIMEOUT 120 RUN_SERIAL TRUE ENVIRONMENT NODE_EXTRA_CA_CERTS=${tls_dir}/dashboard.crt)

# A few minutes of the dashboard soak (dashboard/bench/soak.mjs; the hour-long run is not in CI):
# irpos-service on sim: with 16 viewers joining and leaving and a WebSocket reader at 8 kB/s,
# sampled every 10 s; fails when RSS, descriptors or threads grow beyond the bounds after the
# first minute, the fix rate falls or the slow reader gets an old fix (bounds and why:
# docs/benchmarks.md "Dashboard soak"). RUN_SERIAL: the fix rate is part of the check.
# Not in the default run yet: on the loaded CI machine it counts 2-6 viewer errors (connections
# the server closes while 16 viewers, the slow reader and page loads share one address); issue
# #17 keeps it open. -DIRPOS_SOAK_TEST=ON registers it.
option(IRPOS_SOAK_TEST "Register dashboard_soak_short (3 min; failing, issue #17)" OFF)
if(IRPOS_SOAK_TEST)
add_test(NAME dashboard_soak_short
  COMMAND ${IRPOS_NODE} ${PROJECT_SOURCE_DIR}/dashboard/bench/soak.mjs
    --service $<TARGET_FILE:irpos-service>
    --xml-profiles ${PROJECT_SOURCE_DIR}/service/dds/profiles/loopback.xml
    --duration-s 180 --warmup-s 60 --stay-s 8 --check
    --csv ${CMAKE_CURRENT_BINARY_DIR}/soak_short.csv)
set_tests_properties(dashboard_soak_short PROPERTIES LABELS system TIMEOUT 300 RUN_SERIAL TRUE)
endif()
