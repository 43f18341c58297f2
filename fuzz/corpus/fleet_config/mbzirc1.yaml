# One MAV on the MBZIRC Challenge 1 arena (deploy/arenas/mbzirc_ch1.yaml): it takes off, finds
# the platform on its track, follows it and lands on it. `platform_track` (the scenario's
# platform.centre_m and heading_deg) makes every mission TASK_LAND_ON_PLATFORM with this pose.
# The coverage keys plan the mission's waypoints (not flown for a landing); the altitude is the
# take-off height, the search's is the agent's platform.planner.search_altitude_m.
camera:
  fov_deg: 90
  aspect: 0.75
  overlap: 0.2
speed_mps: 2.0
acceleration_mps2: 4.0
altitude_m: 5
altitude_step_m: 1
agents:
  - id: 1
    altitude_m: 5
platform_track: {east: 0, north: 0, heading_deg: 0}
