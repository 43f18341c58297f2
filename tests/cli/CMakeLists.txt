# Every program answers --help and exits 0.
foreach(prog aerie aerie-gs aerie-agent aerie-sim)
  add_test(NAME cli.${prog}.help COMMAND ${prog} --help)
endforeach()

# The operator CLI reads the task arena and prints its parts.
add_test(NAME cli.aerie.arena
  COMMAND aerie arena ${PROJECT_SOURCE_DIR}/tests/data/polygons/mbzirc_ch3.geojson)
set_tests_properties(cli.aerie.arena PROPERTIES
  PASS_REGULAR_EXPRESSION "extent +90.0 m east x 60.0 m north")
# ... and refuses a bad one with the reason and a non-zero exit.
add_test(NAME cli.aerie.arena_bad
  COMMAND aerie arena ${PROJECT_SOURCE_DIR}/tests/data/polygons/README.md)
set_tests_properties(cli.aerie.arena_bad PROPERTIES WILL_FAIL TRUE)

# The planner on the task arena writes every output file.
add_test(NAME cli.aerie.plan
  COMMAND aerie plan ${PROJECT_SOURCE_DIR}/tests/data/polygons/mbzirc_ch3.geojson --agents 3
          --out ${CMAKE_CURRENT_BINARY_DIR}/plan_out)
set_tests_properties(cli.aerie.plan PROPERTIES
  PASS_REGULAR_EXPRESSION "wrote plan.json, plan.geojson, plan.svg and 3 .plan files")
# ... and refuses bad input with exit code 2 and nothing written.
add_test(NAME cli.aerie.plan_bad_input
  COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/plan_bad_input.sh $<TARGET_FILE:aerie>
          ${PROJECT_SOURCE_DIR}/tests/data/polygons)
# The ground station refuses a semaphore database it cannot open, naming the file.
add_test(NAME cli.aerie-gs.semaphore_bad_db
  COMMAND ${CMAKE_COMMAND} -E env sh -c
    "{ echo nodes: && $<TARGET_FILE:aerie> keygen --force \"$1.key\" --role ground_station; } >\"$1.yaml\" && $<TARGET_FILE:aerie-gs> --bus memq:// --key \"$1.key\" --fleet \"$1.yaml\" --semaphore-db /no/such/dir/semaphore.db --duration 1 2>&1; test $? -eq 1"
    sh ${CMAKE_CURRENT_BINARY_DIR}/gs_semaphore)
set_tests_properties(cli.aerie-gs.semaphore_bad_db PROPERTIES
  PASS_REGULAR_EXPRESSION "/no/such/dir/semaphore.db")
# Every daemon refuses a private key file that group or others can read (exit 2, how to fix it,
# the key never echoed), and a key that is not the fleet file's key of the node.
add_test(NAME cli.keys.refused
  COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/keys_refused.sh $<TARGET_FILE:aerie>
          $<TARGET_FILE:aerie-gs> $<TARGET_FILE:aerie-agent> $<TARGET_FILE:aerie-sim>)
set_tests_properties(cli.keys.refused PROPERTIES PASS_REGULAR_EXPRESSION "PASS")

# One exit-code scheme for every program (README, "Exit codes"): 0, 1 runtime failure, 2 bad
# usage or input (NaN options, endless files, a negative arena, an unknown key with the valid ones).
add_test(NAME cli.exit_codes
  COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/exit_codes.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.exit_codes PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 300)

# A whole lockstep mission from the deploy/ configs (the real agents, ground-station services and
# simulator in one process): summary.json, determinism, fault injection, bad options.
add_test(NAME cli.aerie.demo_lockstep
  COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/demo_lockstep.sh $<TARGET_FILE:aerie>
          ${CMAKE_CURRENT_BINARY_DIR}/demo_lockstep)
set_tests_properties(cli.aerie.demo_lockstep PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 300)

# aerie demo as separate processes over real LCM udpm (a private network namespace, as the
# protocol udpm tests): the ground station killed mid-mission; a short trial in which the agents'
# cameras (rendered in each agent process) find a disc and pick it. Runs alone: five processes
# at --rate 5 need the machine's two cores.
add_executable(demo_udpm_test demo_udpm_test.cpp demo_udpm_pickup_test.cpp
  ${PROJECT_SOURCE_DIR}/tests/protocol/udpm_main.cpp
 )
target_link_libraries(demo_udpm_test PRIVATE aerie_udpm_sandbox aerie_groundstation GTest::gtest
                      nlohmann_json::nlohmann_json aerie_warnings)
target_include_directories(demo_udpm_test PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(demo_udpm_test PRIVATE
  AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(demo_udpm_test aerie aerie-gs aerie-agent aerie-sim)
gtest_discover_tests(demo_udpm_test DISCOVERY_MODE PRE_TEST
                     PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE)

# The on-board binary stays light: none of the ground station's libraries are in aerie-agent,
# neither linked (CGAL's GMP/MPFR, SQLite, ImGui) nor compiled in (CGAL, Beast, ImGui symbols).
# Its own NEEDED entries, not ldd's closure: OpenCV's ximgproc (EDLines) needs imgcodecs, whose
# GDAL brings sqlite and gmp along; the agent itself calls neither.
add_test(NAME cli.aerie-agent.links_no_ground_station_libraries
  COMMAND sh -c "! readelf -d \"$1\" | grep NEEDED | grep -i -E 'gmp|mpfr|sqlite|imgui|cgal' && ! nm -C \"$1\" | grep -E 'CGAL::|boost::beast|ImGui' && echo CLEAN"
          sh $<TARGET_FILE:aerie-agent>)
set_tests_properties(cli.aerie-agent.links_no_ground_station_libraries PROPERTIES
  PASS_REGULAR_EXPRESSION "CLEAN")

# aerie detect --ch1 on saved frames of the simulator's renderer (tests/cli/detect_ch1_test.cpp).
aerie_test(detect_ch1_test SOURCES detect_ch1_test.cpp
  LIBS aerie_sim opencv_imgcodecs nlohmann_json::nlohmann_json)
add_dependencies(detect_ch1_test aerie)
# `aerie detect` on saved frames against the perception library's calls, and its refusals.
find_package(OpenCV REQUIRED imgcodecs)
aerie_test(detect_test
  SOURCES detect_test.cpp
  LIBS aerie_perception aerie_hal_sim_camera nlohmann_json::nlohmann_json opencv_imgcodecs)
add_dependencies(detect_test aerie)

# A campaign's results: seed lists, rows from demo summaries, percentiles, CSV, JSON and the page.
aerie_test(campaign_results_test SOURCES campaign_results_test.cpp LIBS aerie_cli_campaign)

# The pages' escaping.
aerie_test(html_escape_test SOURCES html_escape_test.cpp LIBS aerie_cli_html)

# report.html's figures and the end-of-run table from a made-up run (the demo's own run folder
# is checked by cli.aerie.demo_artefacts).
aerie_test(run_report_html_test SOURCES run_report_html_test.cpp LIBS aerie_cli_report)

# aerie campaign through GNU parallel on this host (--emit-jobs, parallel --sshlogin :, --merge),
# the same seeds run by aerie campaign itself, the faults' effects and bad options.
add_test(NAME cli.aerie.campaign_parallel
  COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/campaign_parallel.sh $<TARGET_FILE:aerie>
          ${CMAKE_CURRENT_BINARY_DIR}/campaign_parallel)
set_tests_properties(cli.aerie.campaign_parallel PROPERTIES PASS_REGULAR_EXPRESSION "PASS"
                     TIMEOUT 900)

# The run folder of a shortened lockstep demo, every artefact checked (demo_artefacts.sh): the
# flight log passes PRAGMA integrity_check, lcm-logplayer replays the LCM log into a real
# subscriber (lcm_channel_counter) that gets every message of every channel, report.html opens
# in Debian's Chromium (playwright-core from the web.browser.setup fixture) without console
# errors or requests and shows its figures. Screenshot: build/cli-test/artefacts/report.png.
add_executable(lcm_channel_counter lcm_channel_counter.cpp)
target_link_libraries(lcm_channel_counter PRIVATE aerie_msgs aerie_warnings)
add_test(NAME cli.aerie.demo_artefacts
  COMMAND ${PROJECT_SOURCE_DIR}/tests/cli/demo_artefacts.sh $<TARGET_FILE:aerie>
          $<TARGET_FILE:lcm_channel_counter> ${LCM_LOGPLAYER} ${CMAKE_BINARY_DIR}/web-test
          ${CMAKE_BINARY_DIR}/cli-test/artefacts)
set_tests_properties(cli.aerie.demo_artefacts PROPERTIES
  FIXTURES_REQUIRED web_browser SKIP_RETURN_CODE 77 TIMEOUT 300 RUN_SERIAL TRUE)
