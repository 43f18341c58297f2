# Mission scoring from synthetic bus messages with known answers, fed by hand and over a bus.
aerie_test(mission_score_test
  SOURCES
    bus_scorer_test.cpp
    landing_score_test.cpp
    mission_score_test.cpp
  LIBS aerie_sil_score)

# A whole mission in lockstep with the relay and the drop-box semaphore in the loop.
aerie_test(lockstep_mission_test
  SOURCES lockstep_mission_test.cpp
  LIBS aerie_sil
  PROPERTIES TIMEOUT 300)

# Fault specs for lockstep runs (KIND@T[:ARG]) and the lossy radio view of the bus.
aerie_test(fault_plan_test
  SOURCES fault_plan_test.cpp lossy_bus_test.cpp
  LIBS aerie_sil)

# Challenge 1: one seeded landing on the moving platform in lockstep.
aerie_test(lockstep_landing_test
  SOURCES lockstep_landing_test.cpp
  LIBS aerie_sil
  PROPERTIES TIMEOUT 600)
