# MBZIRC Challenge 3 (search, pick and deliver) with three MAVs. Every key is optional; the
# defaults are the values below unless noted. Units in the key names; frame: enu around `origin`.
name: ch3
seed: 1                      # scenario seed: objects, wind, every sensor (std::mt19937_64 each)
origin: {latitude_deg: 24.4672, longitude_deg: 54.6031, height_m: 0}  # arena centre
arena: {size_m: [90, 60]}    # east x north, centred on the origin
physics: {rate_hz: 400, truth_rate_hz: 50, clock_rate_hz: 10}
mav_model:
  mass_kg: 3.5
  roll_tau_s: 0.257
  pitch_tau_s: 0.259
  roll_gain: 0.75
  pitch_gain: 0.78
  yaw_rate_tau_s: 0.1
  yaw_p_gain: 2.0            # [1/s] absolute yaw reference -> rate
  yaw_rate_max: 1.5          # [rad/s]
  drag: 0.01                 # [1/s] linear drag on air-relative velocity
  thrust_min: 5.0            # [m/s^2] mass-normalised (nominal mass), while armed
  thrust_max: 20.0
  tilt_max_deg: 25
  crash_speed_mps: 2.0       # ground contact faster than this is a crash
  collision_radius_m: 1.0    # MAV centres closer than this collide
  leg_height_m: 0.35
battery: {cells: 4, capacity_ah: 10, internal_resistance_ohm: 0.015, idle_current_a: 1.0,
          current_coeff: 0.15, initial_charge: 1.0, cell_full_v: 4.2, cell_empty_v: 3.3}
wind: {mean_mps: [2.0, 1.0, 0.0], gust_std_mps: 1.0, gust_tau_s: 2.0}
# A MAV with a camera of its own: `camera:` in its item, the same keys over the scenario's camera,
# e.g. {id: 3, position: [-41, 3, 0], camera: {resolution: [1024, 768], rate_hz: 10}}.
mavs:                        # the launch points of deploy/arenas/mbzirc_ch3.* (landing zone, west edge)
  - {id: 1, position: [-41, -3, 0], yaw_deg: 0}
  - {id: 2, position: [-41, 0, 0], yaw_deg: 0}
  - {id: 3, position: [-41, 3, 0], yaw_deg: 0}
objects:
  static_count: 10           # red, green, blue in turn
  moving_count: 6            # yellow, random speed and heading, turning at the arena edges
  large_count: 3             # orange
  moving_speed_min_mps: 0.3
  moving_speed_max_mps: 1.3889   # 5 km/h
  small_diameter_m: 0.2
  small_mass_kg: 0.5
  large_mass_kg: 2.0
  margin_m: 3.0
  dropbox: [0, 0]            # [m] enu centre of the drop box (the DZ at the arena centre)
  dropbox_size_m: 1.0        # objects landing inside the box's footprint are delivered
  dropping_zone_size_m: 10.0 # square around the box (the arena's DZ): landing here counts too
  dropbox_airspace_margin_m: 1.0   # the box's airspace: its footprint grown by 1 m a side,
  dropbox_airspace_height_m: 4.0   # up to 4 m; two MAVs in it at once: dropbox_violations
  plate_diameter_m: 0.16     # ferromagnetic plate on each disc's top, under a layer of paint;
  plate_tolerance_m: 0.01    # its centre within 1 cm of the disc's (seeded per object)
  paint_min_m: 0.00005       # paint thickness, uniform in [0.05, 0.4] mm (seeded per object):
  paint_max_m: 0.0004        # the air gap the magnet holds across
camera:                      # the nadir camera of every MAV (rendered only where an agent takes frames)
  enabled: true
  preset: ch3                # ch3: the values below; ch1: 752x480 equidistant fisheye at 50 Hz.
                             # Default preset: ch1 when the platform is enabled, else ch3.
                             # Keys below override the preset.
  model: pinhole_radial      # pinhole_radial (k1, k2 as cv::projectPoints) or equidistant (fisheye)
  resolution: [2048, 1536]   # [px] width, height; alone it keeps the field of view (scales fx..cy)
  rate_hz: 5                 # [Hz] frames per simulated second
  intrinsics: {fx: 1024, fy: 1024, cx: 1023.5, cy: 767.5}   # [px]; or instead:
  # fov_deg: 90              # horizontal field of view; fx = fy from it, cx, cy at the centre
  distortion: {k1: -0.08, k2: 0.01}   # pinhole_radial only
  # max_view_angle_deg: 74.48  # (preset: 1.30 rad) rays further than this from the axis show the horizon colour
  mount: {offset_m: [0, 0, 0], roll_deg: 0, pitch_deg: 0, yaw_deg: 0}
                             # [m] [body] optical centre; angles about body x, y, z applied to
                             # the nadir mounting (axis down body -z, image up = body forward);
                             # body x forward, y left: pitch_deg < 0 looks ahead
  ground_downsample: 4       # ground texture sampled once per 4 x 4 pixel block (speed)
  lighting: {variation: true, brightness_amplitude: 0.15, white_balance_amplitude: 0.08,
             period_s: 60}   # slow brightness and white-balance drift (seeded phases)
  texture: {m_per_px: 0.04, size_px: 1024}   # ground texture: resolution [m], tile side [px]
sensors:
  imu: {rate_hz: 200, accel_noise_std: 0.02, gyro_noise_std: 0.002, accel_bias_std: 0.05,
        gyro_bias_std: 0.005, accel_bias_walk: 0.001, gyro_bias_walk: 0.0001}
  vio: {rate_hz: 30, position_noise_std: 0.01, velocity_noise_std: 0.02, yaw_noise_std: 0.002,
        position_drift: 0.01, yaw_drift: 0.0005}
  gnss:
    rate_hz: 10
    fixed_h_std: 0.02
    fixed_v_std: 0.10
    float_h_std: 0.3
    float_v_std: 0.6
    single_h_std: 1.5
    single_v_std: 3.0
    bias_tau_s: 60
    fix_acquire_s: 3.0       # fresh corrections this long before FIXED
    float_after_s: 5.0       # corrections older than this: FLOAT
    single_after_s: 30.0     # older than this: SINGLE
    satellites: 16
    outages: []              # e.g. [{start_s: 120, duration_s: 30}]: no fix at all
  lidar: {rate_hz: 100, noise_std: 0.02, max_range_m: 40, dropout_prob: 0.0}
  battery: {rate_hz: 10, noise_std: 0.02}
  # The EPM gripper (sim/scenario.hpp GripperParams): a pick-up latches at the touch when the
  # magnet is on and offset, slip, tilt and contact force are within the thresholds and the
  # holding force exceeds the weight; held, a disc is lost when mass * |a + g| exceeds it.
  gripper:
    rate_hz: 50
    pad_offset_m: 0.3          # shaft mount below the body origin (a held disc's top)
    shaft_stroke_m: 0.05       # face 0.05 m lower at rest (level with the legs); retracts 0.05 m
    shaft_stiffness_npm: 300   # contact force = v_down * sqrt(k * mass) + unsupported weight
    magnet_diameter_m: 0.04
    holding_force_n: 18        # on the objects' plates at zero gap (150 N on thick plain steel)
    gap_decay_m: 0.001         # holding force * exp(-paint / 1 mm) * face over plate * cos(tilt)
    max_offset_m: 0.07         # magnet axis to plate centre
    max_slip_speed_mps: 0.35   # relative horizontal speed pad-disc
    max_tilt_deg: 15           # the ball joint's range
    max_contact_force_n: 20    # 0.62 m/s onto the disc with the thrust carrying the weight
    hall_range_m: 0.005        # Hall sensors: plate within 5 mm of the face (paint included)
    hall_max_offset_m: 0.065   # ... and its centre within 6.5 cm of the magnet's axis
base: {station_id: 17, arp_period_s: 5, observation_period_s: 1,
       position: {latitude_deg: 24.4670, longitude_deg: 54.6029, height_m: 2.0}}
