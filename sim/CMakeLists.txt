# Software-in-the-loop world and the HAL's simulated backend.

# The agent's link to a simulator in another process (RemoteHal and the wire form of the HAL):
# small, no OpenCV, no world; what an agent process links to fly in a multi-process SIL run.
add_library(aerie_sim_link
  remote_hal.cpp
  sim_link.cpp)
target_include_directories(aerie_sim_link PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_sim_link PUBLIC aerie_protocol Eigen3::Eigen PRIVATE aerie_warnings)

# The camera of an agent process (RemoteCamera: renders from the published world state) with the
# renderer and the scenario it reads; OpenCV core + imgproc, still no world. An agent without a
# camera links aerie_sim_link alone.
find_package(OpenCV REQUIRED core imgproc)
add_library(aerie_sim_camera_link
  camera.cpp
  remote_camera.cpp
  scenario.cpp)
target_link_libraries(aerie_sim_camera_link PUBLIC aerie_sim_link aerie_protocol ${OpenCV_LIBS}
                      PRIVATE aerie_warnings)
target_include_directories(aerie_sim_camera_link SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

add_library(aerie_sim
  hal_server.cpp
  rtcm_base.cpp
  sim_hal.cpp
  world.cpp)
target_link_libraries(aerie_sim PUBLIC aerie_protocol aerie_agent aerie_sim_link
                      aerie_sim_camera_link PRIVATE PkgConfig::GEOGRAPHICLIB aerie_warnings)

add_executable(aerie-sim main.cpp)
target_link_libraries(aerie-sim PRIVATE aerie_sim CLI11::CLI11 aerie_warnings)

# Scoring a mission from bus messages (ground truth, status, odometry); measures coverage with
# coverage/ (CGAL), so only tools and tests link it, never aerie-sim or the agent.
add_library(aerie_sim_score score/mission_score.cpp)
target_link_libraries(aerie_sim_score PUBLIC aerie_protocol aerie_coverage Eigen3::Eigen
                      PRIVATE aerie_warnings)

# A whole mission in one lockstep process: world, agents and ground-station services (the
# agents are the real aerie_agent; the ground station's libraries are linked here, never into
# the agent).
add_library(aerie_sim_mission mission/lockstep_mission.cpp)
target_link_libraries(aerie_sim_mission PUBLIC aerie_sim aerie_sim_score aerie_agent
                      aerie_groundstation aerie_semaphore_server PRIVATE aerie_warnings)
