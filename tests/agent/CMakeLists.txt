aerie_test(agent_test
  SOURCES
    eskf_test.cpp
    tracking_controller_test.cpp
    collision_avoidance_test.cpp
  LIBS aerie_agent aerie_sim
  PROPERTIES TIMEOUT 300)
