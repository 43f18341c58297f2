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
