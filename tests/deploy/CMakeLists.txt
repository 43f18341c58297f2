# The systemd units and site files of deploy/ run as installed: verified by systemd-analyze, their
# ExecStart lines expanded as systemd does and run against the real daemons on a real LCM bus.
add_test(NAME deploy.systemd_units
  COMMAND ${PROJECT_SOURCE_DIR}/deploy/with-loopback-multicast.sh
          ${PROJECT_SOURCE_DIR}/tests/deploy/systemd_units.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.systemd_units PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 120)

# The mission across hosts made of network namespaces (deploy/netns-fleet.sh): on one host, with
# one MAV's radio cut at 60 s, with 30 % loss on the radio. Skipped (77, the reason printed)
# where this machine allows no network namespaces or nftables.
add_test(NAME deploy.netns_fleet
  COMMAND ${PROJECT_SOURCE_DIR}/tests/deploy/netns_fleet.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/deploy-test/netns-fleet)
set_tests_properties(deploy.netns_fleet PROPERTIES PASS_REGULAR_EXPRESSION "PASS"
                     SKIP_RETURN_CODE 77 LABELS netns RUN_SERIAL TRUE TIMEOUT 300)
