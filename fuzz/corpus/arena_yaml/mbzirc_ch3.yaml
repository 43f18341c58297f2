# The MBZIRC 2017 Challenge 3 arena in enu metres: 90 m x 60 m, the dropping zone (DZ) around
# the drop box in the middle, the landing zone (LZ) on the west edge with three launch points.
origin: {latitude: 24.4672, longitude: 54.6031, height: 0}
arena:
  enu: [[-45, -30], [45, -30], [45, 30], [-45, 30]]
keepouts:
  - name: DZ
    enu: [[-5, -5], [5, -5], [5, 5], [-5, 5]]
  - name: LZ
    enu: [[-45, -5], [-37, -5], [-37, 5], [-45, 5]]
dropbox: {enu: [0, 0]}
launches:
  - {agent: 1, enu: [-41, -3]}
  - {agent: 2, enu: [-41, 0]}
  - {agent: 3, enu: [-41, 3]}
