aerie_test(sim_test
  SOURCES
    camera_test.cpp
    rtcm_base_test.cpp
    scenario_test.cpp
    sim_hal_test.cpp
    world_test.cpp
  LIBS aerie_sim)
find_package(OpenCV REQUIRED calib3d imgcodecs)
target_link_libraries(sim_test PRIVATE opencv_calib3d opencv_imgcodecs)  # camera_test

# aerie-sim in real time: 1 s of wall time at 10x on an in-process LCM URL, RTCM on a free port.
add_test(NAME aerie_sim_realtime_smoke
         COMMAND aerie-sim --scenario ${PROJECT_SOURCE_DIR}/deploy/scenarios/ch3.yaml --rate 10
                 --duration 1 --bus memq:// --rtcm-port 0)
set_tests_properties(aerie_sim_realtime_smoke PROPERTIES TIMEOUT 30
                     PASS_REGULAR_EXPRESSION "simulated (9|10)\\.[0-9]+ s")

# Mission scoring from synthetic bus messages with known answers.
aerie_test(mission_score_test
  SOURCES mission_score_test.cpp
  LIBS aerie_sim_score)

# A whole mission in lockstep with the relay and the drop-box semaphore in the loop.
aerie_test(lockstep_mission_test
  SOURCES lockstep_mission_test.cpp
  LIBS aerie_sim_mission
  PROPERTIES TIMEOUT 300)
