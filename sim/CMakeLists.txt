# Software-in-the-loop world and the HAL's simulated backend.
add_library(aerie_sim
  rtcm_base.cpp
  scenario.cpp
  sim_hal.cpp
  world.cpp)
target_link_libraries(aerie_sim PUBLIC aerie_protocol aerie_agent
                      PRIVATE PkgConfig::GEOGRAPHICLIB aerie_warnings)

add_executable(aerie-sim main.cpp)
target_link_libraries(aerie-sim PRIVATE aerie_sim CLI11::CLI11 aerie_warnings)
