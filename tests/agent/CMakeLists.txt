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
    control/loop_timing_test.cpp
    delivery/delivery_test.cpp
  LIBS aerie_agent aerie_sim aerie_semaphore_server
  PROPERTIES TIMEOUT 300)
# The agent node and whole missions in lockstep: real agents on the simulator rig, the real
# ground-station mission manager (this test binary links ground-station libraries; the agent
# library and binary never do).
aerie_test(agent_sil_test
  SOURCES
    agent_node_test.cpp
    delivery/delivery_flight_test.cpp
    fleet_flight_test.cpp
    fleet/rtcm_udp_link_test.cpp
  LIBS aerie_sil
  PROPERTIES TIMEOUT 600)

# aerie-agent's parameter file through the real binary: --print-params, the example file in
# deploy/agent/, and refusals with file:line:col.
add_test(NAME agent.aerie-agent.params
  COMMAND ${PROJECT_SOURCE_DIR}/tests/agent/agent_params_cli.sh $<TARGET_FILE:aerie-agent>
          $<TARGET_FILE:aerie> ${PROJECT_SOURCE_DIR}/deploy/agent/params.yaml)
set_tests_properties(agent.aerie-agent.params PROPERTIES PASS_REGULAR_EXPRESSION "PASS" TIMEOUT 60)

# Challenge 1 perception and tracking (agent/landing/) on frames of the simulator's renderer.
aerie_test(landing_test
  SOURCES
    landing/detection_footprint_test.cpp
    landing/interception_planner_test.cpp
    landing/landing_machine_test.cpp
    landing/lidar_safety_test.cpp
    landing/motion_primitive_test.cpp
    landing/platform_detector_test.cpp
    landing/platform_filter_test.cpp
    landing/platform_search_test.cpp
    landing/track_test.cpp
  LIBS aerie_landing aerie_sim
  PROPERTIES TIMEOUT 300)
