# The HAL's backends. The simulator backend: its wire form alone, and RemoteHal against a SimHal
# and HalServer of a twin world in the same process (this test links the simulator; the agent
# never does).
aerie_test(hal_sim_test
  SOURCES
    sim/remote_hal_test.cpp
    sim/sim_link_test.cpp
  LIBS aerie_hal_sim aerie_sim)
