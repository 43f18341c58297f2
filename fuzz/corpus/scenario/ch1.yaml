# MBZIRC Challenge 1: land on the platform driving the figure eight. Keys as in ch3.yaml.
name: ch1
seed: 1
origin: {latitude_deg: 24.4672, longitude_deg: 54.6031, height_m: 0}
arena: {size_m: [110, 60]}
mavs:
  - {id: 1, position: [0, -28, 0]}
objects: {enabled: false}
platform:
  enabled: true
  radius_m: 20               # two circles of this radius ...
  centre_distance_m: 55      # ... whose centres are this far apart, joined by crossing straights
  centre_m: [0, 0]           # where the straights cross, enu
  heading_deg: 0             # line through the circle centres, from east
  deck_height_m: 1.5
  size_m: 1.5                # square deck
  start_s: random            # arc length at t = 0: drawn from the seed (or metres along the lap)
  schedule:                  # speed_kmh holds until until_s; the last one holds after
    - {until_s: 360, speed_kmh: 15}
    - {until_s: 720, speed_kmh: 10}
    - {until_s: 1200, speed_kmh: 5}
wind: {mean_mps: [1.0, 0.0, 0.0], gust_std_mps: 0.5, gust_tau_s: 2.0}
camera:                      # keys as in ch3.yaml; the ch1 preset is the default with a platform
  enabled: true
  preset: ch1                # 752 x 480 equidistant fisheye, fx = fy = 338 px, 50 Hz
  model: equidistant
  resolution: [752, 480]
  rate_hz: 50
  intrinsics: {fx: 338, fy: 338, cx: 375.5, cy: 239.5}
  # max_view_angle_deg: 71.62  # (preset: 1.25 rad)
  ground_downsample: 2
sensors:
  lidar: {rate_hz: 100, noise_std: 0.02, max_range_m: 40}
