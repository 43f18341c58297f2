# The MBZIRC Challenge 1 arena in enu metres: 110 m x 60 m around the platform's figure-eight
# track (deploy/scenarios/ch1.yaml drives it there; the fleet file deploy/fleets/mbzirc1.yaml
# gives the ground station its pose), one MAV launching south of the crossing.
origin: {latitude: 24.4672, longitude: 54.6031, height: 0}
arena:
  enu: [[-55, -30], [55, -30], [55, 30], [-55, 30]]
launches:
  - {agent: 1, enu: [0, -28]}
