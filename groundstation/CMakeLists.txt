# Ground station services.

add_library(aerie_groundstation
  fleet_config.cpp
  fleet_registry.cpp
  fleet_view.cpp
  flight_log.cpp
  ground_station.cpp
  logged_fleet.cpp
  mission_distribution.cpp
  mission_manager.cpp
  ntrip_caster.cpp
  ntrip_gga.cpp
  ntrip_protocol.cpp
  ntrip_sourcetable.cpp
  operator_client.cpp
  operator_gateway.cpp
  recorder.cpp
  reliable_commands.cpp
  replanner.cpp
  rtcm_file_transport.cpp
  rtcm_ntrip_transport.cpp
  rtcm_relay.cpp
  rtcm_relay_core.cpp
  rtcm_serial_transport.cpp
  rtcm_source.cpp
  rtcm_tcp_transport.cpp
  rtcm_transport.cpp
  rtcm_udp_transport.cpp
  trial_score.cpp)
target_include_directories(aerie_groundstation PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_groundstation
  PUBLIC aerie_protocol aerie_coverage aerie_semaphore aerie_semaphore_server aerie_sqlite
  PRIVATE PkgConfig::GEOGRAPHICLIB aerie_warnings)

add_executable(aerie-gs daemon/main.cpp)
target_link_libraries(aerie-gs PRIVATE aerie_groundstation aerie_web CLI11::CLI11 aerie_warnings)
