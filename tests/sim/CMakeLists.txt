aerie_test(sim_test
  SOURCES
    rtcm_base_test.cpp
    scenario_test.cpp
    sim_hal_test.cpp
    world_test.cpp
  LIBS aerie_sim)
