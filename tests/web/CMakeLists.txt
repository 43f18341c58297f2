# The dashboard server: the HTTP/WebSocket transport and the dashboard on a real ground station,
# both over real sockets on 127.0.0.1 (raw_http: a client that sends malformed bytes too).
aerie_test(web_test
  SOURCES
    arena_setup_test.cpp
    background_planner_test.cpp
    dashboard_fuzz_test.cpp
    dashboard_load_test.cpp
    dashboard_test.cpp
    http_server_test.cpp
    raw_http.cpp
    replay_dashboard_test.cpp
  LIBS aerie_web)

# The dashboard in Debian's Chromium (headless, through playwright-core from npm; no browser
# download) over a real-time multi-process mission: see dashboard_browser.sh. The fixture
# installs playwright-core into build/web-test; screenshots stay in build/web-test/artefacts.
find_program(CHROMIUM chromium PATHS /usr/bin NO_DEFAULT_PATH)
find_program(NPM npm)
find_program(NODE node)
set(aerie_web_node_dir ${CMAKE_BINARY_DIR}/web-test)
add_test(NAME web.browser.setup
  COMMAND ${NPM} install --no-audit --no-fund --prefix ${aerie_web_node_dir} playwright-core)
set_tests_properties(web.browser.setup PROPERTIES FIXTURES_SETUP web_browser TIMEOUT 300)
add_test(NAME web.browser.dashboard
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/dashboard_browser.sh $<TARGET_FILE:aerie>
          ${aerie_web_node_dir} ${aerie_web_node_dir}/artefacts)
set_tests_properties(web.browser.dashboard PROPERTIES
  FIXTURES_REQUIRED web_browser SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
# The replay in the same browser over a recorded lockstep flight: see replay_browser.sh.
add_test(NAME web.browser.replay
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/replay_browser.sh $<TARGET_FILE:aerie>
          ${aerie_web_node_dir} ${aerie_web_node_dir}/artefacts/replay)
set_tests_properties(web.browser.replay PROPERTIES
  FIXTURES_REQUIRED web_browser TIMEOUT 300 RUN_SERIAL TRUE)
if(NOT CHROMIUM OR NOT NPM OR NOT NODE)
  message(WARNING "chromium, npm or node missing (deploy/install-deps.sh installs them): "
                  "web.browser.* will fail")
endif()

# aerie-gs --http / --http-token-file / --http off, and its errors (aerie_gs_http.sh).
add_test(NAME web.aerie-gs.http
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/aerie_gs_http.sh $<TARGET_FILE:aerie-gs>
          ${CMAKE_CURRENT_BINARY_DIR}/aerie_gs_http)
set_tests_properties(web.aerie-gs.http PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 60)
