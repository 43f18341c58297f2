# The systemd units and site files of deploy/ run as installed: verified by systemd-analyze, their
# ExecStart lines expanded as systemd does and run against the real daemons on a real LCM bus.
add_test(NAME deploy.systemd_units
  COMMAND ${PROJECT_SOURCE_DIR}/deploy/with-loopback-multicast.sh
          ${PROJECT_SOURCE_DIR}/tests/deploy/systemd_units.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
          ${PROJECT_SOURCE_DIR})
set_tests_properties(deploy.systemd_units PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 120)
