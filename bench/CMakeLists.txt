find_package(benchmark REQUIRED)
add_executable(protocol_bench protocol_bench.cpp)
target_link_libraries(protocol_bench PRIVATE aerie_protocol benchmark::benchmark aerie_warnings)
target_include_directories(protocol_bench PRIVATE ${PROJECT_SOURCE_DIR})
# Ed25519 signing and verification per message beside HMAC-SHA256, and a fleet's second of both.
add_executable(signing_bench signing_bench.cpp)
target_link_libraries(signing_bench PRIVATE aerie_protocol OpenSSL::Crypto benchmark::benchmark
                      aerie_warnings)
target_include_directories(signing_bench PRIVATE ${PROJECT_SOURCE_DIR})

# RTCM framer throughput and relay latency, with RTKLIB's str2str in the same run when present.
find_program(STR2STR str2str)
add_executable(rtcm_bench rtcm_bench.cpp)
target_link_libraries(rtcm_bench PRIVATE aerie_groundstation aerie_udpm_sandbox benchmark::benchmark aerie_warnings)
target_include_directories(rtcm_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(rtcm_bench PRIVATE
  AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" STR2STR="${STR2STR}")
add_executable(semaphore_bench semaphore_bench.cpp)
target_link_libraries(semaphore_bench PRIVATE aerie_semaphore_server benchmark::benchmark
                      aerie_warnings)
target_include_directories(semaphore_bench PRIVATE ${PROJECT_SOURCE_DIR})

# Coverage planning time (task arena, N = 3; 40 vertices with 8 holes, N = 8).
add_executable(coverage_bench coverage_bench.cpp)
target_link_libraries(coverage_bench PRIVATE aerie_coverage benchmark::benchmark aerie_warnings)
target_include_directories(coverage_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(coverage_bench PRIVATE AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Ground-station cost of 100 MAVs' odometry, status and heartbeats (mission manager + fleet view).
add_executable(fleet_bench fleet_bench.cpp)
target_link_libraries(fleet_bench PRIVATE aerie_groundstation benchmark::benchmark aerie_warnings)
target_include_directories(fleet_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(fleet_bench PRIVATE AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Real-time factor of a lockstep Challenge 3 world with 3 MAVs, sensors on, cameras off.
add_executable(sim_bench sim_bench.cpp)
target_link_libraries(sim_bench PRIVATE aerie_sim benchmark::benchmark aerie_warnings)
target_include_directories(sim_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(sim_bench PRIVATE AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Telemetry recorder: insert rate from an in-process feed, and end to end on LCM udpm against the
# stock lcm-logger (see the file's header).
find_package(SQLite3 REQUIRED)
add_executable(recorder_bench recorder_bench.cpp)
target_link_libraries(recorder_bench PRIVATE aerie_groundstation aerie_udpm_sandbox SQLite::SQLite3
                      benchmark::benchmark aerie_warnings)
target_include_directories(recorder_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(recorder_bench PRIVATE
  AERIE_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}" AERIE_BENCH_DIR="${CMAKE_BINARY_DIR}"
  LCM_LOGGER="${LCM_LOGGER}")
add_dependencies(recorder_bench aerie-gs)
# Nadir camera: one 2048 x 1536 (Challenge 3) and one 752 x 480 fisheye (Challenge 1) frame.
add_executable(camera_bench camera_bench.cpp)
target_link_libraries(camera_bench PRIVATE aerie_sim benchmark::benchmark aerie_warnings)
target_include_directories(camera_bench PRIVATE ${PROJECT_SOURCE_DIR})
# Challenge 1: platform detectors on one fisheye frame against EDLines over the whole frame; a
# particle filter step against the KD-tree process model; grid against KD-tree nearest point.
add_executable(landing_bench landing_bench.cpp)
target_link_libraries(landing_bench PRIVATE aerie_landing aerie_sim benchmark::benchmark
                      aerie_warnings)
target_include_directories(landing_bench PRIVATE ${PROJECT_SOURCE_DIR})
# Object detection: perception::Detector at full and quarter resolution beside the plain OpenCV
# pipeline on the same rendered Challenge 3 frames, with the ratios.
add_executable(perception_bench perception_bench.cpp)
target_link_libraries(perception_bench PRIVATE aerie_perception aerie_hal_sim_camera
                      benchmark::benchmark aerie_warnings)
target_include_directories(perception_bench PRIVATE ${PROJECT_SOURCE_DIR})
# Seeking in a 20-minute flight log: aerie replay's index beside reading the rows from the start.
add_executable(replay_bench replay_bench.cpp)
target_link_libraries(replay_bench PRIVATE aerie_groundstation benchmark::benchmark aerie_warnings)
target_include_directories(replay_bench PRIVATE ${PROJECT_SOURCE_DIR})
# The web dashboard with 100 simulated MAVs beside 3: CPU of the HTTP/WebSocket side per second of
# traffic, and the page's frame rate in headless Chromium (dashboard_frame_rate.mjs, through the
# playwright-core that the web.browser.setup test installs into build/web-test).
add_executable(dashboard_bench dashboard_bench.cpp)
target_link_libraries(dashboard_bench PRIVATE aerie_web benchmark::benchmark aerie_warnings)
target_include_directories(dashboard_bench PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(dashboard_bench PRIVATE
  AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}" AERIE_BINARY_DIR="${CMAKE_BINARY_DIR}")

# Challenge 1 figures: seeded lockstep landings and their distribution (not a Google Benchmark).
add_executable(landing_runs landing_runs.cpp)
target_link_libraries(landing_runs PRIVATE aerie_sil CLI11::CLI11 aerie_warnings)
target_include_directories(landing_runs PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(landing_runs PRIVATE AERIE_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
