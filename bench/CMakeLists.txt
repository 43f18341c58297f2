find_package(benchmark REQUIRED)
add_executable(protocol_bench protocol_bench.cpp)
target_link_libraries(protocol_bench PRIVATE aerie_protocol benchmark::benchmark aerie_warnings)
target_include_directories(protocol_bench PRIVATE ${PROJECT_SOURCE_DIR})

# RTCM framer throughput and relay latency, with RTKLIB's str2str in the same run when present.
find_program(STR2STR str2str)
add_executable(rtcm_bench rtcm_bench.cpp ${PROJECT_SOURCE_DIR}/tests/protocol/udpm_env.cpp)
target_link_libraries(rtcm_bench PRIVATE aerie_groundstation benchmark::benchmark aerie_warnings)
target_include_directories(rtcm_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(rtcm_bench PRIVATE
  AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" STR2STR="${STR2STR}")
add_executable(semaphore_bench semaphore_bench.cpp)
target_link_libraries(semaphore_bench PRIVATE aerie_semaphore_server benchmark::benchmark
                      aerie_warnings)
target_include_directories(semaphore_bench PRIVATE ${PROJECT_SOURCE_DIR})
# Real-time factor of a lockstep Challenge 3 world with 3 MAVs, sensors on, cameras off.
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE aerie_sim benchmark::benchmark aerie_warnings)
target_include_directories(sim_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(sim_bench PRIVATE AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
