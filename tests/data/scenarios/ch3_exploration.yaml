# The Challenge 3 scenario of deploy/scenarios/ch3.yaml (its arena, MAVs, wind, sensors and RTK
# base: the defaults) without objects and with the cameras off: the exploration alone, light
# enough for several multi-process missions in one test (tests/deploy/netns_fleet.sh).
name: ch3-exploration
seed: 1
mavs:
  - {id: 1, position: [-41, -3, 0], yaw_deg: 0}
  - {id: 2, position: [-41, 0, 0], yaw_deg: 0}
  - {id: 3, position: [-41, 3, 0], yaw_deg: 0}
objects: {enabled: false}
camera: {enabled: false}
