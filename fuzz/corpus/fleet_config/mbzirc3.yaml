# Three MAVs on the MBZIRC 2020 challenge 3 arena (deploy/arenas/mbzirc_ch3.geojson).
# aerie-gs --arena deploy/arenas/mbzirc_ch3.geojson --fleet FLEET --key gs.key, where FLEET is
# this file with the fleet's nodes section added (README.md, Security: aerie keygen prints each
# node's line):
#   nodes:
#     - {id: 1000, role: ground_station, public_key: HEX}
#     - {id: 1, role: agent, public_key: HEX}
camera:
  fov_deg: 90      # [deg] lateral field of view
  aspect: 0.75     # [-] along-track over across-track footprint (4:3, long side across)
  overlap: 0.2     # [-] between neighbouring sweeps
speed_mps: 2.0
acceleration_mps2: 4.0
altitude_m: 5
altitude_step_m: 1
agents:
  - id: 1          # launch point from the arena file
    altitude_m: 5
  - id: 2
    altitude_m: 6
  - id: 3
    altitude_m: 7
