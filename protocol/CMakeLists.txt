# Message types: generated at build time from msgs/*.lcm by lcm-gen (re-run when a type, the
# generator script or lcm-gen itself changes).
file(GLOB AERIE_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/msgs/*.lcm)
list(SORT AERIE_LCM_TYPES)
set(AERIE_MSGS_DIR ${CMAKE_BINARY_DIR}/generated)
set(AERIE_MSGS_HEADERS "")
foreach(t IN LISTS AERIE_LCM_TYPES)
  get_filename_component(name ${t} NAME_WE)
  list(APPEND AERIE_MSGS_HEADERS ${AERIE_MSGS_DIR}/aerie_msgs/${name}.hpp)
endforeach()
list(APPEND AERIE_MSGS_HEADERS ${AERIE_MSGS_DIR}/aerie_msgs/all_types.hpp)

add_custom_command(
  OUTPUT ${AERIE_MSGS_HEADERS}
  COMMAND ${CMAKE_COMMAND} -DLCM_GEN=${LCM_GEN} -DOUT_DIR=${AERIE_MSGS_DIR} -DPACKAGE=aerie_msgs
          "-DTYPES=${AERIE_LCM_TYPES}" -P ${PROJECT_SOURCE_DIR}/cmake/lcm_generate.cmake
  DEPENDS ${AERIE_LCM_TYPES} ${LCM_GEN} ${PROJECT_SOURCE_DIR}/cmake/lcm_generate.cmake
  COMMENT "lcm-gen: aerie_msgs"
  VERBATIM)
add_custom_target(aerie_msgs_gen DEPENDS ${AERIE_MSGS_HEADERS})

add_library(aerie_msgs INTERFACE)
add_dependencies(aerie_msgs aerie_msgs_gen)
target_include_directories(aerie_msgs SYSTEM INTERFACE ${AERIE_MSGS_DIR})
target_link_libraries(aerie_msgs INTERFACE PkgConfig::LCM)

add_library(aerie_protocol
  atomic_file.cpp
  bounded_read.cpp
  child_process.cpp
  config.cpp
  params.cpp
  geodesy.cpp
  heartbeat.cpp
  inprocess_bus.cpp
  lcm_bus.cpp
  lcm_log_writer.cpp
  node_process.cpp
  lockstep_executor.cpp
  message_checks.cpp
  message_policy.cpp
  node_key.cpp
  paced_lockstep.cpp
  points_table.cpp
  ramp_profile.cpp
  realtime_executor.cpp
  rtcm3.cpp
  roster.cpp
  rtcm_dedup.cpp
  signing.cpp
  simulation_keys.cpp
  sim_clock_executor.cpp)
target_include_directories(aerie_protocol PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_protocol
  PUBLIC aerie_msgs Eigen3::Eigen Boost::headers OpenSSL::Crypto yaml-cpp spdlog::spdlog
         Threads::Threads
  PRIVATE PkgConfig::GEOGRAPHICLIB aerie_warnings)

# The SQLite layer, a target of its own: what stores something links it (the lease server, the
# recorder and the flight-log readers); the agent, which links aerie_protocol, never does.
find_package(SQLite3 REQUIRED)
add_library(aerie_sqlite sqlite.cpp)
target_include_directories(aerie_sqlite PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_sqlite PRIVATE SQLite::SQLite3 aerie_warnings)

# LCM udpm kept on this host (a private network namespace with multicast on lo) for tests and
# benchmarks; no daemon links it.
add_library(aerie_udpm_sandbox udpm_sandbox.cpp)
target_link_libraries(aerie_udpm_sandbox PUBLIC aerie_protocol PRIVATE aerie_warnings)
