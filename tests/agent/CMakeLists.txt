aerie_test(agent_test
  SOURCES
    eskf_test.cpp
    mission_machine_test.cpp
    navigator_test.cpp
    # The planner's flight-time model itself (Eigen only), compiled in rather than linking
    # aerie_coverage (CGAL): the navigator test compares the flown time with it.
    ${PROJECT_SOURCE_DIR}/coverage/flight_time.cpp
    tracking_controller_test.cpp
    collision_avoidance_test.cpp
  LIBS aerie_agent aerie_sim
  PROPERTIES TIMEOUT 300)
