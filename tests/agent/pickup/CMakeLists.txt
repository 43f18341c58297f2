# Challenge 3 on board: target choice and the servo law (pure logic).
aerie_test(pickup_test
  SOURCES
    servo_test.cpp
    target_choice_test.cpp
  LIBS aerie_agent)
# Picks flown in lockstep on the simulator with the real ground station (links the ground
# station's libraries through aerie_sil; the agent never does).
aerie_test(pick_flight_test
  SOURCES
    pick_flight_test.cpp
  LIBS aerie_sil
  PROPERTIES TIMEOUT 900)
