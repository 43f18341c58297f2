aerie_test(agent_test
  SOURCES
    estimation/eskf_test.cpp
    mission/mission_machine_test.cpp
    navigation/navigator_test.cpp
    # The planner's flight-time model itself (Eigen only), compiled in rather than linking
    # aerie_coverage (CGAL): the navigator test compares the flown time with it.
    ${PROJECT_SOURCE_DIR}/coverage/flight_time.cpp
    control/tracking_controller_test.cpp
    control/collision_avoidance_test.cpp
  LIBS aerie_agent aerie_sim
  PROPERTIES TIMEOUT 300)
# The agent node and whole missions in lockstep: real agents on the simulator rig, the real
# ground-station mission manager (this test binary links ground-station libraries; the agent
# library and binary never do).
aerie_test(agent_sil_test
  SOURCES
    agent_node_test.cpp
    fleet_flight_test.cpp
    fleet/rtcm_udp_link_test.cpp
  LIBS aerie_sim_mission
  PROPERTIES TIMEOUT 600)
