# Three MAVs on the MBZIRC 2020 challenge 3 arena (deploy/arenas/mbzirc_ch3.geojson).
# aerie-gs --arena deploy/arenas/mbzirc_ch3.geojson --fleet deploy/fleets/mbzirc3.yaml --keys K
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
