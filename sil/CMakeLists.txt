# Whole-system compositions for software in the loop: the world, the real agents and the ground
# station's services together, and the scoring of a mission. Uses every library but cli/; the
# ground station's libraries are linked here, never into the agent.

# Scoring a mission from bus messages (ground truth, status, odometry); measures coverage with
# coverage/ (CGAL), so only tools and tests link it, never aerie-sim or the agent.
add_library(aerie_sil_score
  bus_scorer.cpp
  landing_score.cpp
  mission_score.cpp)
target_include_directories(aerie_sil_score PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(aerie_sil_score PUBLIC aerie_protocol aerie_coverage Eigen3::Eigen
                      PRIVATE aerie_warnings)

# A whole mission in one lockstep process: world, agents and ground-station services.
add_library(aerie_sil lockstep_mission.cpp fault_plan.cpp lossy_bus.cpp)
target_link_libraries(aerie_sil PUBLIC aerie_sim aerie_sil_score aerie_agent aerie_groundstation
                      aerie_semaphore_server PRIVATE aerie_warnings)
