# Software-in-the-loop world: protocol/, the HAL interface (aerie_hal) and the simulator backend
# of agent/hal/ (aerie_hal_sim: the wire form; aerie_hal_sim_camera: the camera's settings and
# renderer), nothing else.
add_library(aerie_sim
  follower_lag.cpp
  hal_server.cpp
  rtcm_base.cpp
  scenario.cpp
  scenario_keys.cpp
  sim_hal.cpp
  world.cpp)
target_link_libraries(aerie_sim PUBLIC aerie_protocol aerie_hal aerie_hal_sim aerie_hal_sim_camera
                      PRIVATE PkgConfig::GEOGRAPHICLIB aerie_warnings)

add_executable(aerie-sim main.cpp)
target_link_libraries(aerie-sim PRIVATE aerie_sim CLI11::CLI11 aerie_warnings)
