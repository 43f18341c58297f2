# aerie-agent parameters, every one at its default (written by aerie-agent --print-params-yaml).
# A file for --params may give any subset; aerie-agent --print-params documents each key.
timing:
  # Period of the control step: navigator, collision avoidance, MPC, command to the HAL. [s] (0.001 .. 0.1)
  control_period_s: 0.01
telemetry:
  # Period of the odometry_t the agent publishes for the others' collision avoidance. [s] (0.01 .. 10)
  odometry_period_s: 0.2
  # Period of the agent_status_t the agent publishes. [s] (0.05 .. 60)
  status_period_s: 1
mission:
  # Height in enu that ABORT climbs to at least. [m] (0 .. 500)
  safe_altitude_m: 10
  # A mission's arena origin latitude and longitude must be this close to the agent's frame. [deg] (0 .. 1)
  origin_tolerance_deg: 1e-07
  # A mission's arena origin height must be this close to the agent's frame. [m] (0 .. 100)
  origin_height_tolerance_m: 0.01
battery:
  # Cells in series in the pack. (1 .. 24)
  cells: 4
  # Pack internal resistance, for the open-circuit voltage under load. [ohm] (0 .. 1)
  internal_resistance_ohm: 0.015
  # Open-circuit cell voltage of a full pack (100 %). [V] (2 .. 5)
  cell_full_v: 4.2
  # Open-circuit cell voltage of an empty pack (0 %). [V] (2 .. 5)
  cell_empty_v: 3.3
  # State of charge below which the battery is low (RETURN in flight, no take-off). (0 .. 1)
  low_remaining: 0.15
  # How long the charge must stay low before the agent returns. [s] (0 .. 600)
  low_for_s: 5
preflight:
  # START is refused until the estimator's pre-flight check passes.
  required: true
  # The last RTK fix must be FIXED and this fresh. [s] (> 0)
  max_fix_age_s: 0.5
  # Largest accelerometer bias standard deviation (every axis) allowed for take-off. [m/s^2] (> 0)
  max_accel_bias_std_mps2: 0.03
  # Largest gyro bias standard deviation (every axis) allowed for take-off. [rad/s] (> 0)
  max_gyro_bias_std_radps: 0.002
  # Largest horizontal position standard deviation allowed for take-off. [m] (> 0)
  max_position_std_m: 0.1
  # Largest mean |RTK - estimate| over the recent FIXED fixes allowed for take-off. [m] (> 0)
  max_rtk_vio_disagreement_m: 0.25
  # FIXED fixes fused in a row, none rejected, needed for take-off. (1 .. 10000)
  min_fixed_fixes: 20
estimation:
  imu:
    # Accelerometer white noise per sample. [m/s^2] (> 0)
    accel_noise_std_mps2: 0.03
    # Gyro white noise per sample. [rad/s] (> 0)
    gyro_noise_std_radps: 0.003
    # Random walk of the accelerometer bias. [m/s^2/sqrt(s)] (> 0)
    accel_bias_walk: 0.002
    # Random walk of the gyro bias. [rad/s/sqrt(s)] (> 0)
    gyro_bias_walk: 2e-04
  vio:
    # Random walk of the VIO frame's origin (its position drift). [m/sqrt(s)] (> 0)
    position_walk: 0.015
    # Random walk of the VIO frame's heading (its yaw drift). [rad/sqrt(s)] (> 0)
    yaw_walk: 0.001
    # Floor on the variance of a VIO position. [m^2] (> 0)
    position_var_min: 1e-04
    # Floor on the variance of a VIO attitude. [rad^2] (> 0)
    rotation_var_min: 1e-05
    # Floor on the variance of a VIO velocity. [m^2/s^2] (> 0)
    velocity_var_min: 4e-04
  initial:
    # Position uncertainty until the first GNSS fix. [m] (> 0)
    position_std_m: 10
    # Initial velocity uncertainty. [m/s] (> 0)
    velocity_std_mps: 0.5
    # Initial roll and pitch uncertainty. [rad] (> 0)
    tilt_std_rad: 0.05
    # Initial uncertainty of the VIO frame's heading against enu. [rad] (> 0)
    odom_yaw_std_rad: 0.05
    # Initial accelerometer bias uncertainty. [m/s^2] (> 0)
    accel_bias_std_mps2: 0.1
    # Initial gyro bias uncertainty. [rad/s] (> 0)
    gyro_bias_std_radps: 0.01
  rtk:
    # RTK FIXED position variance, east, north, up. [m^2] (> 0)
    fixed_var_m2: [0.0049, 0.0049, 0.01]
    # RTK FLOAT and SINGLE position variance, east, north, up. [m^2] (> 0)
    float_var_m2: [25, 25, 64]
    # FLOAT and SINGLE fixes (correlated for tens of seconds) are fused at most once a period. [s] (>= 0)
    nonfixed_period_s: 1
    # After a return to FIXED the RTK variance starts this many times nominal. (>= 1)
    fix_return_scale: 30
    # Time over which that variance falls back to nominal. [s] (> 0)
    fix_return_ramp_s: 5
    # Recent FIXED residuals the pre-flight RTK/VIO agreement averages. (1 .. 10000)
    residual_window: 20
  gates:
    # Chi-square gate on an RTK position's Mahalanobis distance (3 dof; 16.27 is 99.9 %). (> 0)
    rtk: 16.27
    # Chi-square gate on a VIO update's Mahalanobis distance (9 dof; 27.88 is 99.9 %). (> 0)
    vio: 27.88
    # After this many rejections in a row a measurement is fused, inflated onto the gate. (1 .. 1e+05)
    force_after_rejections: 10
  # IMU history kept for delayed measurements. [s] (0.05 .. 10)
  buffer_s: 1
control:
  model:
    # First-order time constant of the autopilot's roll response. [s] (> 0)
    roll_time_constant_s: 0.257
    # First-order time constant of the autopilot's pitch response. [s] (> 0)
    pitch_time_constant_s: 0.259
    # Achieved over commanded roll angle. (> 0)
    roll_gain: 0.75
    # Achieved over commanded pitch angle. (> 0)
    pitch_gain: 0.78
    # Linear drag coefficient per unit mass. [1/s] (>= 0)
    drag_per_s: 0.01
    # Roll and pitch reference limit of the autopilot; commands never exceed it. [rad] (0.05 .. 1.5)
    tilt_limit_rad: 0.436
    # Smallest mass-normalised thrust commanded in flight. [m/s^2] (>= 0)
    thrust_min_mps2: 5
    # Largest mass-normalised thrust commanded. [m/s^2] (> 0)
    thrust_max_mps2: 20
  mpc:
    # Prediction horizon. [s] (0.1 .. 10)
    horizon_s: 2
    # Step of the prediction (the horizon has round(horizon_s / step_s) steps). [s] (0.01 .. 1)
    step_s: 0.1
    # Weight of the horizontal position error. [1/m^2] (>= 0)
    q_position: 30
    # Weight of the horizontal velocity error. [s^2/m^2] (>= 0)
    q_velocity: 4
    # Weight of the error of the acceleration the current tilt produces. [s^4/m^2] (>= 0)
    q_acceleration: 0
    # Weight of the horizontal input error. [s^4/m^2] (> 0)
    r_input: 1
    # Weight of the vertical position error. [1/m^2] (>= 0)
    q_position_z: 30
    # Weight of the vertical velocity error. [s^2/m^2] (>= 0)
    q_velocity_z: 6
    # Weight of the vertical input error. [s^4/m^2] (> 0)
    r_input_z: 1
    # Share of the achievable tilt the MPC may ask for. (0.1 .. 1)
    input_margin: 0.95
    # The MPC's vertical input stays this far above the smallest thrust. [m/s^2] (>= 0)
    thrust_floor_margin_mps2: 0.2
  observer:
    # Both poles of the velocity disturbance observer (wind, payload, gain errors). [rad/s] (> 0)
    bandwidth_radps: 2
    # The disturbance estimate is clamped to this per axis. [m/s^2] (> 0)
    limit_mps2: 8
avoidance:
  # Centre-to-centre distance to another MAV never to be violated. [m] (> 0)
  min_distance_m: 2
  # Planned clearance beyond the minimum distance. [m] (>= 0)
  margin_m: 1
  # Another MAV whose odometry is this old is forgotten. [s] (> 0)
  obstacle_timeout_s: 1
  # Conflicts further ahead than this are ignored. [s] (> 0)
  lookahead_s: 4
  # A conflict is resolved over at least this long. [s] (> 0)
  min_time_s: 0.6
  # Right-hand tie break of the passing side (hysteresis of the side chosen). [m] (>= 0)
  right_bias_m: 1
  # Share of the needed change of relative velocity this MAV takes. (0 .. 1)
  responsibility: 0.8
  # Scale of the push away from a MAV inside the safe distance. [m/s] (>= 0)
  repulsion_gain_mps: 1
  # Pull of the reference offset back to the path. [1/s] (>= 0)
  return_gain_per_s: 0.4
  # Cap on the rate of the reference offset. [m/s] (> 0)
  max_speed_mps: 5
  # Cap on the acceleration of the reference offset. [m/s^2] (> 0)
  max_accel_mps2: 3.5
  # Time constant of the offset rate towards its target. [s] (> 0)
  rate_time_constant_s: 0.25
  # Braking the closing-speed limit assumes: sqrt(2 brake_accel room). [m/s^2] (> 0)
  brake_accel_mps2: 2
  # Room left beyond the minimum distance when braking ends. [m] (>= 0)
  brake_buffer_m: 0.5
navigation:
  # Default cruise speed (a waypoint may ask for less). [m/s] (> 0)
  speed_mps: 2
  # Ramp limit of every rest-to-rest leg. [m/s^2] (> 0)
  acceleration_mps2: 4
  # Speed of the take-off climb. [m/s] (> 0)
  climb_speed_mps: 1
  # Speed of the landing descent. [m/s] (> 0)
  descent_speed_mps: 0.5
  # A final waypoint or hold point is reached within this distance ... [m] (> 0)
  arrival_radius_m: 0.3
  # ... and slower than this. [m/s] (> 0)
  arrival_speed_mps: 0.3
  # An intermediate waypoint is passed within this distance. [m] (> 0)
  pass_radius_m: 0.5
  # The navigator's landing ends below this height over the landing point, slow. [m] (> 0)
  touchdown_height_m: 0.15
landing:
  # The landing reference presses this far under the standing height at take-off. [m] (>= 0)
  below_takeoff_m: 0.5
  # Touchdown: the reference at least this far below the estimate ... [m] (> 0)
  touchdown_push_m: 0.3
  # ... while slower than this ... [m/s] (> 0)
  touchdown_speed_mps: 0.1
  # ... for this long; then disarmed. [s] (>= 0)
  touchdown_for_s: 1.5
platform:
  track:
    # Radius of each circle of the figure eight. [m] (> 0)
    radius_m: 20
    # Distance between the circle centres (more than twice the radius). [m] (> 0)
    centre_distance_m: 55
    # Half the road's width. [m] (> 0)
    half_width_m: 1.5
  # Height of the deck plane in enu. [m] (>= 0)
  deck_height_m: 1.5
  detector:
    # Side of the square deck. [m] (> 0)
    deck_size_m: 1.5
    # Width of a cross bar. [m] (> 0)
    bar_width_m: 0.15
    # Visible length of a cross bar (the ring's inner diameter). [m] (> 0)
    bar_length_m: 1
    # EDLines: gradient magnitude of an edge pixel [grey levels]. (1 .. 255)
    gradient_threshold: 10
    # EDLines: an anchor's gradient exceeds its neighbours' by this [grey levels]. (0 .. 255)
    anchor_threshold: 2
    # EDLines: Gaussian smoothing. [px] (> 0)
    blur_sigma_px: 1
    # EDLines: largest fitting error of a segment. [px] (> 0)
    line_fit_error_px: 1
    # EDLines: shortest segment. [px] (2 .. 1000)
    min_line_length_px: 8
    # The image is halved while the deck would still span this many pixels ... [px] (> 0)
    pyramid_min_deck_px: 70
    # ... at most this many times. (0 .. 4)
    max_pyramid_level: 2
    # Region of interest: the prediction's uncertainty radius plus this margin. [m] (>= 0)
    roi_margin_m: 0.5
    # Pieces of one edge: directions this close ... [deg] (> 0)
    merge_angle_deg: 4
    # ... ends this close to the line (plus a pixel) ... [m] (>= 0)
    merge_offset_m: 0.03
    # ... and a gap this small (plus two pixels) are merged. [m] (>= 0)
    merge_gap_m: 0.05
    # Quad: shortest side. [m] (> 0)
    quad_min_side_m: 0.35
    # Quad: a segment end this close to a corner meets it. [m] (> 0)
    quad_corner_gap_m: 0.35
    # Quad: sides meet at least this steeply. [deg] (1 .. 90)
    quad_min_corner_angle_deg: 50
    # Cross: shortest segment. [m] (> 0)
    cross_min_segment_m: 0.08
    # Cross: two segments on one line differ in direction ... [deg] (> 0)
    cross_line_angle_deg: 6
    # ... and offset (plus a pixel) by at most this. [m] (> 0)
    cross_line_offset_m: 0.04
    # Cross: gap between the arms at least ... [m] (>= 0)
    cross_gap_min_m: 0.04
    # ... and at most this. [m] (> 0)
    cross_gap_max_m: 0.4
    # Cross: a bar's two edges differ in direction by at most this. [deg] (> 0)
    cross_parallel_angle_deg: 8
    # Cross: a bar's width at least ... [m] (>= 0)
    cross_width_min_m: 0.05
    # ... and at most this. [m] (> 0)
    cross_width_max_m: 0.4
    # Outliers: sigma of a quad's diagonal and side ratios (nominal 1). (> 0)
    sigma_ratio: 0.08
    # Outliers: sigma of a quad's relative scale (nominal 1). (> 0)
    sigma_scale: 0.08
    # Outliers: sigma of a bar's widths. [m] (> 0)
    sigma_width_m: 0.03
    # Outliers: sigma of the crossing square's diagonals. [m] (> 0)
    sigma_diag_m: 0.04
    # Outliers: a detection's likelihood product must reach this. (0 .. 1)
    min_score: 0.2
    # Detections of one detector closer than this are one. [m] (>= 0)
    duplicate_radius_m: 0.4
  tracker:
    # Particles of the filter. (1 .. 1e+06)
    particles: 2500
    # Nominal platform speed (the prior's mean). [m/s] (>= 0)
    speed_mps: 4.166666666666667
    # Prior speed spread (sigma). [m/s] (>= 0)
    speed_sigma_mps: 1.5
    # Speed random walk per step (sigma). [m/s] (>= 0)
    speed_noise_mps: 0.05
    # Steering noise per step (sigma). [rad] (>= 0)
    steering_noise_rad: 0.08
    # Prior lateral offset (sigma). [m] (> 0)
    across_sigma_m: 0.75
    # Lateral offsets are truncated here. [m] (> 0)
    across_limit_m: 2
    # Detection error (sigma). [m] (> 0)
    measurement_sigma_m: 0.3
    # Resample when the effective sample size falls below this share of the particles. (0 .. 1)
    resample_below: 0.5
    # Converged when enough weight lies this close ... [m] (> 0)
    convergence_radius_m: 1
    # ... to the mean: this share. (0 .. 1)
    convergence_mass: 0.75
    # A detection farther than this many sigmas from every particle reseeds ... (> 0)
    reseed_gate_sigma: 6
    # ... this share of the particles at it. (0 .. 1)
    reseed_fraction: 0.3
  footprint:
    # Detection footprint: the deck is found at most this far from the camera ... [m] (> 0)
    max_range_m: 12
    # ... this far off the optical axis ... [deg] (1 .. 179)
    max_off_axis_deg: 55
    # ... with the camera at least this high over the deck ... [m] (>= 0)
    min_height_m: 1
    # ... and its centre this far inside the image's border. [px] (>= 0)
    edge_margin_px: 30
  search:
    # Search: hover candidates along the track this far apart. [m] (> 0)
    candidate_step_m: 4
    # Search: particles drawn by weight to score them. (1 .. 1e+05)
    samples: 250
    # Search: a candidate's mass enters its footprint within this long after arrival ... [s] (> 0)
    window_s: 4
    # ... tested this often. [s] (> 0)
    window_step_s: 0.2
    # Search: arrival times from the minimum-jerk reach at this peak acceleration ... [m/s^2] (> 0)
    reach_accel_mps2: 2.5
    # ... and this peak speed. [m/s] (> 0)
    reach_speed_mps: 7
    # Search: a new hover point must score this many times the current one. (1 .. 100)
    switch_ratio: 1.25
  planner:
    # Search: hover this high (enu z) over the search point. [m] (>= 0)
    search_altitude_m: 8
    # Follow: ride this high above the deck. [m] (>= 0)
    follow_height_m: 2
    # Final approach: descent speed relative to the deck. [m/s] (> 0)
    descent_speed_mps: 0.7
    # Final approach: the descent speed's limit. [m/s] (> 0)
    max_descent_speed_mps: 0.75
    # Final approach: time constant from the present vertical speed to the descent speed. [s] (> 0)
    descent_ramp_s: 0.5
    # Interception candidates every this long ... [s] (> 0)
    node_step_s: 0.2
    # ... up to this far ahead (follow, final approach). [s] (> 0)
    horizon_s: 8
    # ... up to this far ahead (search). [s] (> 0)
    search_horizon_s: 16
    # Cost per second until interception, against the jerk integral. [m^2/s^6] (>= 0)
    time_weight: 100
    # Cost of a ride-along primitive that fails the input test. [m^2/s^5] (>= 0)
    infeasible_cost: 1e+06
    # State limit: speed of every primitive. [m/s] (> 0)
    speed_max_mps: 8
    # State limit: search and follow stay this high above the deck. [m] (>= 0)
    clearance_m: 1
    # Input limit: least mass-normalised thrust. [m/s^2] (>= 0)
    thrust_min_mps2: 5
    # Input limit: most mass-normalised thrust. [m/s^2] (> 0)
    thrust_max_mps2: 20
    # Input limit: tilt of the thrust vector. [rad] (0.01 .. 1.5)
    tilt_max_rad: 0.3
    # Input limit: roll/pitch rate. [rad/s] (> 0)
    body_rate_max_rps: 3
    # The feasibility recursion gives up (infeasible) on sections shorter than this. [s] (> 0)
    min_section_s: 0.02
  safety:
    # Descent check: Mahalanobis distance of the MAV from the deck (2-D) at most this. (> 0)
    over_deck_threshold: 1
    # Descent check: Mahalanobis distance of the lidar's contact point from the deck (3-D). (> 0)
    beam_threshold: 1.5
    # Half the deck's side (its extent in both tests). [m] (> 0)
    deck_half_size_m: 0.75
    # Uncertainty of the deck plane's height. [m] (> 0)
    deck_height_sigma_m: 0.05
    # Lidar range noise. [m] (> 0)
    range_sigma_m: 0.02
  task:
    # Camera: the fisheye's image circle, from the optical axis. [deg] (1 .. 179)
    max_view_angle_deg: 71.62
    # SEARCH -> FOLLOW: the tracker converged and saw the deck this recently; the detector's region of interest from the prediction only while the deck was seen this recently. [s] (> 0)
    converged_seen_s: 0.5
    # FOLLOW -> LAND: within this of the deck horizontally ... [m] (> 0)
    align_radius_m: 0.3
    # ... slower than this relative to it ... [m/s] (> 0)
    align_speed_mps: 0.5
    # ... within this of the follow height ... [m] (> 0)
    align_height_m: 0.6
    # ... seeing the deck in at least this share of the frames ... (0 .. 1)
    align_detection_rate: 0.2
    # ... for this long. [s] (> 0)
    aligned_for_s: 0.3
    # LOST: no detection for this long (FOLLOW, LAND above the blind height). [s] (> 0)
    lost_after_s: 1.5
    # LAND: below this over the deck the camera need not see it (the lidar check holds). [m] (>= 0)
    blind_height_m: 1
    # CONTACT: the lidar within this (the legs' height and its noise) ... [m] (> 0)
    contact_range_m: 0.42
    # ... and sinking slower than this: motors off. [m/s] (> 0)
    contact_speed_mps: 0.2
    # LAND: every lidar sample below this height over the deck is checked ... [m] (> 0)
    safety_below_m: 2.5
    # ... this many failures in a row abort. (1 .. 100)
    unsafe_samples: 3
    # ABORT -> SEARCH: climbed to within this of the follow height. [m] (>= 0)
    climbed_margin_m: 0.3
    # SEARCH: a frame without a detection keeps this share less of the weight inside the detection footprint. (0 .. 0.99)
    detection_probability: 0.5
    # SEARCH: the hover point is chosen again this often. [s] (> 0)
    search_period_s: 0.2
    # Take-off climb speed of a landing mission (the task watches from the take-off on). [m/s] (> 0)
    climb_speed_mps: 2.5
objects:
  # Detection runs off the control thread, frames arriving while it is busy are dropped (off: in the camera reaction, as lockstep runs do).
  worker_thread: true
  # Error of a located detection, per axis. [m] (> 0)
  measurement_std_m: 0.05
  # Height in enu of the ground the objects lie on. [m] (-100 .. 100)
  ground_height_m: 0
  # A confirmed track is reported DETECTED again at most this often. [s] (> 0)
  report_period_s: 2
  # Objects other agents report carried or delivered are skipped for this long. [s] (> 0)
  taken_memory_s: 300
  tracker:
    # Largest distance of a detection from a track's prediction. [m] (> 0)
    gate_m: 1
    # Position random walk of a static object. [m^2/s] (> 0)
    static_position_walk: 1e-04
    # White acceleration noise of a moving object. [m^2/s^3] (> 0)
    moving_acceleration: 0.03
    # Initial velocity uncertainty of a moving object. [m/s] (>= 0)
    moving_speed_std_mps: 1
    # A track not detected for this long ends. [s] (> 0)
    forget_after_s: 3
    # Detections before a track is confirmed. (1 .. 1000)
    confirm_after: 3
pickup:
  # Pick the objects found (off: look, track and report only).
  enabled: true
  # An object attempted this many times is not chosen again. (1 .. 100)
  max_attempts: 3
  # Objects this close to the drop box centre are not targets. [m] (>= 0)
  dropbox_clearance_m: 2
  # A track this close to an object another agent carries or delivered is skipped. [m] (>= 0)
  skip_radius_m: 0.6
  # Objects are chosen only this close to the MAV (well inside the view) ... [m] (> 0)
  max_distance_m: 3.5
  # ... and moving ones after this many detections (a settled velocity). (1 .. 1000)
  moving_min_hits: 6
  # A lost target's successor track lies this close to its predicted position ... [m] (> 0)
  reacquire_radius_m: 1
  # ... once the target is not detected for this long; a track not detected for this long is never chosen as a target. [s] (> 0)
  reacquire_after_s: 0.4
  servo:
    # The gripper's magnet pad below the body origin (body -z). [m] (0 .. 5)
    pad_offset_m: 0.3
    # The pad descends only inside this cone above the target (it stays in view). [deg] (1 .. 80)
    cone_half_angle_deg: 35
    # Centred: the pad's horizontal offset below this ... [m] (> 0)
    ball_radius_m: 0.04
    # ... the pad this high over the target ... [m] (> 0)
    ball_height_m: 0.6
    # ... to within this ... [m] (> 0)
    ball_height_tolerance_m: 0.1
    # ... and slower than this against it: magnet on, last descent. [m/s] (> 0)
    max_relative_speed_mps: 0.12
    # Last descent: back up into the cone beyond this offset. [m] (> 0)
    abort_radius_m: 0.1
    # The reference closes the horizontal gap at most this much faster than the target moves. [m/s] (> 0)
    approach_speed_mps: 1.5
    # Descent inside the cone. [m/s] (> 0)
    descent_speed_mps: 0.6
    # The last descent towards the disc, magnet on. [m/s] (> 0)
    contact_speed_mps: 0.2
    # The last descent aims this far under the target's top. [m] (>= 0)
    press_m: 0.15
    # Climb back to the exploration altitude. [m/s] (> 0)
    lift_speed_mps: 1
    # Lifted this far over the touch without contact: not held, another try from there. [m] (> 0)
    hold_check_height_m: 0.5
    # A descent that stalls without Hall contact lifts too (else it waits for the time-out).
    lift_on_stalled_descent: true
    # Stalled: vertical speed below this ... [m/s] (> 0)
    stall_speed_mps: 0.05
    # ... for this long. [s] (>= 0)
    stall_for_s: 0.5
    # A pick not done in this long fails. [s] (> 0)
    timeout_s: 45
    # The pick fails when the target is not detected for this long. [s] (> 0)
    lost_after_s: 1.5
    # Lifts without the disc before the pick fails. (0 .. 10)
    retries: 1
    # The lift ends this close to the exploration altitude. [m] (> 0)
    altitude_tolerance_m: 0.3
link:
  # Without the ground station's heartbeat for this long the agent flies on alone. [s] (> 0)
  fallback_after_s: 3
  # Period of the heartbeat-age check. [s] (0.001 .. 10)
  check_period_s: 0.1
delivery:
  # Waiting points, zone drop points and zone time slots; agent id's slot is (id - 1) mod this (at least the fleet's size). (1 .. 99)
  slots: 3
  # Direction of slot 0's waiting point from the drop box (enu, from east, counter-clockwise); the others follow every 360 / slots. [deg] (-360 .. 360)
  first_angle_deg: 180
  # Waiting points this far from the drop box centre (outside its airspace). [m] (0.5 .. 100)
  wait_radius_m: 4
  # MAVs move around the box on a ring this far from it (more than the waiting radius). [m] (1 .. 200)
  transit_radius_m: 7
  # Longest chord of the transit ring, as the angle it spans. [deg] (1 .. 90)
  ring_step_deg: 45
  # Held this long by another MAV near a waypoint on the ring (within the collision avoidance's clearance, slower than the arrival speed): on to the next one. [s] (> 0)
  held_off_s: 2
  # Height of the MAV over the box top (or the zone's ground) when it releases the disc. [m] (0.3 .. 20)
  drop_height_m: 1
  # The disc is released within this horizontal distance of the drop point ... [m] (> 0)
  drop_tolerance_m: 0.15
  # ... while the MAV is slower than this. [m/s] (> 0)
  drop_speed_mps: 0.2
  # After the magnet goes off the MAV stays over the drop point this long. [s] (0 .. 30)
  release_time_s: 1
  # Not settled over the drop point after this long: climb out with the disc and retry. [s] (> 0)
  settle_timeout_s: 10
  # Waiting this long at the waiting point without a grant: drop in the dropping zone. [s] (> 0)
  grant_timeout_s: 60
  # Lease (or zone slot) time required beyond the estimated drop leg. [s] (>= 0)
  lease_reserve_s: 3
  # A lease too short for the drop is released and asked for again after this long. [s] (>= 0)
  rerequest_after_s: 2
  zone:
    # Each slot's drop point in the dropping zone lies this far from the zone's centre. [m] (0 .. 100)
    drop_radius_m: 3
    # Length of one slot on the shared clock; a MAV is over the zone only in its own slot. [s] (> 0)
    slot_s: 25
    # Clock disagreement the slots allow for: no start before slot start + this, done by its end - this. [s] (>= 0)
    guard_s: 2
  # Magnet on and Hall contact this long outside PICKUP means a disc is held: deliver it. [s] (>= 0)
  held_confirm_s: 0.5
semaphore:
  # A pending lease request is re-sent this often (its keep-alive). [s] (> 0)
  retry_interval_s: 1
  # No answer from the semaphore server for this long: unreachable (the dropping zone). [s] (> 0)
  unreachable_after_s: 5
  # The lease counts as held until this long before the server's expiry (clock offset plus the time to stop). [s] (>= 0)
  safety_margin_s: 2
trial:
  # From START the MAV is back on the ground at its launch point within this long. [s] (> 0)
  duration_s: 1200
  # Passes over the region, then land at launch; 0: pass after pass while time lasts. (0 .. 1000)
  max_passes: 0
  # Added to the estimated way home (distance / speed, descent, touchdown) when deciding to leave. [s] (>= 0)
  return_margin_s: 30
