# Ground station services.

add_library(aerie_groundstation
  fleet_config.cpp
  fleet_view.cpp
  flight_log.cpp
  mission_manager.cpp
  recorder.cpp
  rtcm_relay.cpp
  rtcm_relay_core.cpp)
target_include_directories(aerie_groundstation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_groundstation
  PUBLIC aerie_protocol aerie_coverage aerie_semaphore aerie_semaphore_server aerie_sqlite
  PRIVATE aerie_warnings)

add_executable(aerie-gs main.cpp)
target_link_libraries(aerie-gs PRIVATE aerie_groundstation CLI11::CLI11 aerie_warnings)
